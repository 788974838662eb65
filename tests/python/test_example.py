"""examples/pst_study.py runs headless (Agg) from the test run and draws its figure: a PNG of the
size it asks for, not blank, and printed PSTs that are physical (between 0 and 1, larger for the
brighter coating: scattered light scales with the wall reflectance)."""
import os
import re
import subprocess
import sys

import matplotlib.image


def test_pst_study_draws_its_figure(source_dir, tmp_path):
    out = tmp_path / "pst_study.png"
    p = subprocess.run([sys.executable, str(source_dir / "examples" / "pst_study.py"), str(out), "--rays", "5000"],
                       capture_output=True, text=True, timeout=120, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)
    assert image.shape[:2] == (500, 800)
    assert image.std() > 0.01  # curves drawn, not a blank canvas
    values = {}
    for line in p.stdout.splitlines():
        if "PST(" in line:
            name, rest = line.split(": ", 1)
            values[name] = [float(v) for v in re.findall(r"= ([0-9.e+-]+)", rest)]
    assert len(values) == 2
    dark, bright = values["black paint, Lambertian 4 %"], values["worn paint, Lambertian 10 %"]
    assert all(0 < v < 1 for v in dark + bright)
    assert all(b > d for b, d in zip(bright, dark))
