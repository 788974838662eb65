"""stray.albedo, stray.detect, stray.focal_map and stray.run against the CLI: the summary dict of
run is the summary.json `stray run` writes for the same scenario and seed (every number of the
headline, cases and PST curves equal; only the run's own metadata differs), detect equals `stray
detect --json`, and the albedo cases are those of the run."""
import json

import numpy as np
import pytest

import stray

META = {"timings_s", "threads", "scenario_file"}


@pytest.fixture(scope="module")
def cli_summary(cli, fast_scenario, tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    cli("run", fast_scenario, "--out", out, "--seed", 4, "--quiet")
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def py_summary(fast_scenario, tmp_path_factory):
    out = tmp_path_factory.mktemp("pyrun") / "out"
    summary = stray.run(fast_scenario, seed=4, out=str(out))
    # out= writes the run's files; its summary.json is the dict returned.
    assert json.loads((out / "summary.json").read_text()) == summary
    assert (out / "report.html").exists() and (out / "pst_exit.csv").exists()
    return summary


def test_run_summary_equals_cli(cli_summary, py_summary):
    assert set(py_summary) == set(cli_summary)
    for key in set(cli_summary) - META:
        assert py_summary[key] == cli_summary[key], key
    assert py_summary["seed"] == 4
    assert py_summary["headline"]["pst_exit_at_exclusion"] > 0


def test_albedo_cases_are_the_runs(fast_scenario, py_summary):
    pst_exit = stray.pst(fast_scenario, seed=4)
    pst_focal = stray.pst(fast_scenario, receiver="focal", seed=4)
    cases = stray.albedo(fast_scenario, pst_exit=pst_exit, pst_focal=pst_focal)
    assert [(c.altitude_km, c.elevation_deg) for c in cases] == [(500, 25), (500, 30), (600, 25), (600, 30)]
    for c, s in zip(cases, py_summary["cases"]):
        assert c.entrance_irradiance_w_m2 == s["entrance_irradiance_w_m2"]
        assert c.exit_irradiance_w_m2 == s["exit_irradiance_w_m2"]
        assert c.focal_irradiance_w_m2 == s["focal_irradiance_w_m2"]
        assert c.sun_exit_irradiance_w_m2 == s["sun_exit_irradiance_w_m2"]
        assert c.meets_requirement == s["meets_requirement"]
        # The spectrum: W/m^2 per bin, 1 deg bins (albedo.bin_deg), E_G <= E_n bin by bin.
        e_g, e_n = c.spectrum_entrance_w_m2, c.spectrum_normal_w_m2
        assert e_g.shape == e_n.shape == (len(c.spectrum_theta_deg), len(c.spectrum_psi_deg))
        assert c.spectrum_theta_deg[1] - c.spectrum_theta_deg[0] == pytest.approx(1.0)
        assert e_g.sum() == pytest.approx(c.entrance_irradiance_w_m2, rel=1e-9)
        assert np.all(e_g <= e_n * (1 + 1e-12))
    bare = stray.albedo(fast_scenario, altitudes_km=700, elevations_deg="20:30:10")
    assert len(bare) == 2 and bare[0].exit_irradiance_w_m2 is None
    assert bare[0].entrance_irradiance_w_m2 > bare[1].entrance_irradiance_w_m2 > 0  # lower boresight, more Earth


def test_detect_equals_cli(cli_json, fast_scenario):
    for args, kwargs in [((), {}), (("--scenario", fast_scenario), {"scenario": fast_scenario})]:
        cli = cli_json("detect", "--stray-w-m2", 1e-8, *args)
        py = stray.detect(1e-8, **kwargs)
        for key, value in py.items():
            assert cli[key] == value, key
        # Every key of the CLI's verdict but those naming the scenario it came from.
        assert set(py) == set(cli) - {"scenario", "worst_case"}


def test_focal_map_shape_extent_and_calibration(fast_scenario):
    m = stray.focal_map(fast_scenario, rays=20000, pixels=32, size_mm=20.0)
    e = m.irradiance_w_m2
    assert e.shape == (32, 32) and e.dtype == np.float64 and np.all(e >= 0)
    assert m.extent_mm == [-10.0, 10.0, -10.0, 10.0]
    assert m.pixel_area_m2 == pytest.approx((0.02 / 32) ** 2)
    # W/m^2 per pixel: the sum times the pixel area is the landing power, the mean the map's mean.
    assert e.sum() * m.pixel_area_m2 == pytest.approx(m.integral_w, rel=1e-9)
    assert e.mean() == pytest.approx(m.mean_w_m2, rel=1e-6)
    c = stray.focal_map(fast_scenario, theta_deg=10, rays=20000, pixels=32)
    assert c.irradiance_w_m2.max() > 0 and "collimated" in c.source


def test_focal_map_equals_cli_render(cli_json, fast_scenario, tmp_path):
    # The Earth map of the scenario's first albedo case, at the CLI's default size (the focal mask
    # with a 25 % margin): the same powers and mean irradiance as `stray render --scenario --json`.
    cli = cli_json("render", "--scenario", fast_scenario, "--rays", 20000, "--pixels", 32, "--seed", 2,
                   "--out", tmp_path / "earth.png")
    m = stray.focal_map(fast_scenario, rays=20000, pixels=32, seed=2)
    assert (cli["altitude_km"], cli["elevation_deg"]) == (500, 25)
    assert m.direct_power_w == cli["direct_power_w"]
    assert m.scattered_power_w == cli["scattered_power_w"]
    assert m.mean_w_m2 == cli["map_mean_irradiance_w_m2"]
    assert m.mean_err_w_m2 == cli["map_mean_irradiance_err_w_m2"]
    assert m.mean_w_m2 > 0
    assert m.integral_w == pytest.approx(cli["map"]["integral_w"], rel=1e-6)
