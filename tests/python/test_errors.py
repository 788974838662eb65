"""Bad input raises stray.InputError (a ValueError) whose message is, word for word, what the CLI
prints after 'stray: error: ' before exiting 2 for the same input."""
import pytest

import stray


def cli_message(cli, *args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("stray: error: ")
    return p.stderr[len("stray: error: "):].rstrip("\n")


def test_bad_scenario_file(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[pst]\nrays = 2000\nbogus_key = 1\n")
    expected = cli_message(cli, "pst", "--scenario", bad)
    with pytest.raises(stray.InputError) as e:
        stray.pst(str(bad))
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)


def test_bad_set_key(cli, tmp_path):
    expected = cli_message(cli, "run", "--set", "pst.rays=0", "--out", tmp_path / "o")
    with pytest.raises(stray.InputError) as e:
        stray.run({"pst": {"rays": 0}})
    assert str(e.value) == expected
    expected = cli_message(cli, "run", "--set", "pst.no_such_key=1", "--out", tmp_path / "o")
    with pytest.raises(stray.InputError) as e:
        stray.Scenario().set("pst.no_such_key", 1)
    assert str(e.value) == expected


def test_bad_angles(cli, fast_scenario):
    expected = cli_message(cli, "pst", "--scenario", fast_scenario, "--angles", "10:0:5")
    with pytest.raises(stray.InputError) as e:
        stray.pst(fast_scenario, angles="10:0:5")
    assert str(e.value) == expected


def test_bad_material(cli, fast_scenario):
    expected = cli_message(cli, "pst", "--scenario", fast_scenario, "--material", "*=velvet:0.1")
    with pytest.raises(stray.InputError) as e:
        stray.pst(fast_scenario, material=["*=velvet:0.1"])
    assert str(e.value) == expected


def test_help_states_units():
    doc = stray.pst.__doc__
    assert "DEGREES" in doc and "dimensionless" in doc and "seed" in doc
    assert "W/m^2" in stray.focal_map.__doc__ and "KM" in stray.albedo.__doc__
    assert "degrees" in stray.PstResult.theta_deg.__doc__


def test_rays_bound():
    # --rays and pst.rays stop at 1e10 (docs/cli.md "Size limits"); so does rays=.
    with pytest.raises(stray.InputError, match=r"--rays: 1000000000000 is outside \[1, 10000000000\]"):
        stray.pst(rays=10**12)
    with pytest.raises(stray.InputError, match="--rays: 0 is outside"):
        stray.pst(rays=0)
