"""A notebook-style PST study with the Python module `stray` (docs/python.md).

The exit PST curve of the default starmapper baffle (the vaned baffle of the built-in scenario)
for two wall coatings, with 1-sigma error bars, on one log axis. Each cell below is what one
notebook cell would hold.

    PYTHONPATH=build/python python3 examples/pst_study.py [OUT.png] [--rays N] [--seed S]

Writes OUT.png (default: pst_study.png in a new temporary folder) and prints one line per
coating: the PST at 20, 40 and 60 degrees off axis.
"""
import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")  # headless: the figure goes to a file
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stray  # noqa: E402

# %% Arguments
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("out", nargs="?", help="figure file (.png)")
parser.add_argument("--rays", type=int, default=20000, help="adjoint paths per curve (the scenario says 500000)")
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args()
out = args.out or os.path.join(tempfile.mkdtemp(prefix="stray_"), "pst_study.png")

# %% The scenario: the built-in default with a coarser angle grid
scenario = stray.Scenario()  # = assets/scenarios/starmapper.toml
scenario.set("pst.angles_deg", "0:90:2")
coatings = {
    "black paint, Lambertian 4 %": "*=lambertian:0.04",
    "worn paint, Lambertian 10 %": "*=lambertian:0.10",
}

# %% Trace one curve per coating (the same seed, so the difference is the coating's)
curves = {name: stray.pst(scenario, material=[rule], rays=args.rays, seed=args.seed)
          for name, rule in coatings.items()}

# %% Figure: PST with 1-sigma bars, log scale
fig, ax = plt.subplots(figsize=(8, 5), dpi=100)
for name, c in curves.items():
    lit = c.pst > 0  # a log axis cannot show the zeros
    ax.errorbar(c.theta_deg[lit], c.pst[lit], yerr=c.pst_err[lit], capsize=2, marker=".", label=name)
ax.set_yscale("log")
ax.set_xlabel("off-axis angle θ [deg]")
ax.set_ylabel("exit PST = E_out / E_in")
ax.set_title(f"Default starmapper baffle, {args.rays} adjoint paths, seed {args.seed}")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out)
print(f"figure: {out}")

# %% The numbers
for name, c in curves.items():
    at = {t: c.pst[np.flatnonzero(c.theta_deg == t)[0]] for t in (20.0, 40.0, 60.0)}
    print(f"{name}: " + ", ".join(f"PST({t:g} deg) = {v:.3e}" for t, v in at.items()))
