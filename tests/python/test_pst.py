"""stray.pst: the numbers of `stray pst --scenario FILE --json` for the same seed, rays and angles,
bit for bit (both call raytrace::compute_pst on the same problem; the JSON writes doubles so that
they read back exactly), whatever the thread count, as numpy arrays of the documented shapes."""
import numpy as np
import pytest

import stray


def compare(result, cli_points):
    # Every documented column equals the CLI's JSON exactly (==, not approx).
    assert len(result) == len(cli_points)
    assert result.theta_deg.tolist() == [p["theta_deg"] for p in cli_points]
    assert result.psi_deg.tolist() == [p["psi_deg"] for p in cli_points]
    assert result.pst.tolist() == [p["pst"] for p in cli_points]
    assert result.pst_err.tolist() == [p["pst_err"] for p in cli_points]
    assert result.direct.tolist() == [p["direct"] for p in cli_points]
    assert result.scattered.tolist() == [p["scattered"] for p in cli_points]
    assert result.by_order.tolist() == [p["by_order"] for p in cli_points]
    assert list(result.by_part) == result.part_names
    for i, p in enumerate(cli_points):
        assert {name: column[i] for name, column in result.by_part.items()} == p["by_part"]
    assert result.points() == cli_points


@pytest.mark.parametrize("method,angles", [("adjoint", "0:90:10"), ("forward", "10:50:20")])
def test_exit_pst_equals_cli_json(cli_json, fast_scenario, method, angles):
    cli = cli_json("pst", "--scenario", fast_scenario, "--rays", 3000, "--angles", angles, "--method", method,
                   "--seed", 7, "--threads", 2)
    r = stray.pst(fast_scenario, rays=3000, angles=angles, method=method, seed=7, threads=1)
    assert r.rays == cli["rays"] and r.method == cli["method"] and r.seed == cli["seed"] == 7
    assert r.receiver == cli["receiver"]
    compare(r, cli["points"])
    assert np.all(r.pst[r.theta_deg < 90] > 0)  # the tube wall sees every source in front of the entrance


@pytest.mark.parametrize("receiver,extra", [("exit", []), ("focal", ["--mask", "nslit"])])
def test_baffle_mode_equals_cli_json(cli_json, tmp_path, receiver, extra):
    # The contract's words (CLI.md "Python"): baffle=PATH, material=[...], angles="A:B:STEP", and
    # the defaults of `stray pst --baffle` (forward, 100000 rays unless given, seed 1, R = 28 mm, f = 100 mm).
    tube = stray.generate_baffle("tube", {"radius_mm": 28.0, "length_mm": 100.0})
    mesh = tmp_path / "tube.obj"
    tube.export(mesh)
    cli = cli_json("pst", "--baffle", mesh, "--material", "*=lambertian:0.04", "--angles", "0:60:20", "--rays", 3000,
                   "--receiver", receiver, *extra)
    kw = {"mask": extra[1]} if extra else {}
    r = stray.pst(baffle=str(mesh), material=["*=lambertian:0.04"], angles="0:60:20", rays=3000, receiver=receiver, **kw)
    assert r.method == cli["method"] == "forward" and r.seed == cli["seed"] == 1
    compare(r, cli["points"])
    assert stray.pst(baffle=mesh, material="*=lambertian:0.04", angles=[0, 20, 40, 60], rays=3000,
                     receiver=receiver, **kw).pst.tolist() == r.pst.tolist()
    with pytest.raises(stray.InputError, match="--angles A:B:STEP is required with --baffle"):
        stray.pst(baffle=mesh, material="*=lambertian:0.04")
    with pytest.raises(stray.InputError, match="no material rule given"):
        stray.pst(baffle=mesh, angles="10")


def test_focal_pst_equals_cli_json(cli_json, fast_scenario):
    cli = cli_json("pst", "--scenario", fast_scenario, "--receiver", "focal", "--rays", 3000, "--angles", "0:40:10",
                   "--seed", 3)
    r = stray.pst(fast_scenario, receiver="focal", rays=3000, angles=[0, 10, 20, 30, 40], seed=3)
    compare(r, cli["points"])
    assert r.by_mechanism.shape == (5, 4)
    assert r.mechanism_names == ["direct", "baffle", "optics_scatter", "ghost"]


def test_shapes_units_and_sums(fast_scenario):
    # by_order has max_order + 1 columns and sums to the PST; direct + scattered = PST.
    r = stray.pst(fast_scenario, rays=2000, angles="0:90:2", max_order=4)
    n = 46
    for name in ("theta_deg", "psi_deg", "pst", "pst_err", "direct", "scattered", "truncated_fraction"):
        a = getattr(r, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
    assert r.theta_deg[0] == 0.0 and r.theta_deg[-1] == 90.0  # degrees, not radians
    assert r.by_order.shape == (n, 5)
    assert r.part_names and list(r.by_part) == r.part_names
    assert all(isinstance(v, np.ndarray) and v.shape == (n,) for v in r.by_part.values())
    np.testing.assert_allclose(sum(r.by_part.values()), r.scattered, rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(r.by_order.sum(axis=1), r.pst, rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(r.direct + r.scattered, r.pst, rtol=1e-12, atol=1e-300)
    assert np.all(r.pst_err >= 0)
    assert r.csv().splitlines()[0].startswith("theta_deg,psi_deg,pst,pst_err")


def test_threads_and_seed(fast_scenario):
    # The same seed gives the same numbers on 1 and 2 threads; another seed gives others.
    one = stray.pst(fast_scenario, rays=2048, angles="20:60:20", threads=1, seed=5)
    two = stray.pst(fast_scenario, rays=2048, angles="20:60:20", threads=2, seed=5)
    other = stray.pst(fast_scenario, rays=2048, angles="20:60:20", threads=2, seed=6)
    assert one.pst.tolist() == two.pst.tolist()
    assert one.pst.tolist() != other.pst.tolist()


def test_scenario_from_dict_and_baffle(fast_scenario):
    # A dict of keys over the default equals the same keys in a file; a generated Baffle replaces
    # the scenario's mesh.
    keys = {"baffle": {"preset": "tube", "set": {"radius_mm": 28.0, "length_mm": 100.0}},
            "pst": {"angles_deg": "0:90:2", "rays": 2000, "exclusion_angle_deg": 20.0},
            "earth": {"step_deg": 1.0},
            "albedo": {"altitudes_km": "500:600:100", "elevations_deg": "25:30:5", "bin_deg": 1.0},
            "orbit": {"samples": 4}}
    from_dict = stray.pst(keys, angles="10:30:10")
    from_file = stray.pst(fast_scenario, angles="10:30:10")
    assert from_dict.pst.tolist() == from_file.pst.tolist()
    s = stray.Scenario(fast_scenario)
    s.set("pst.rays", 2000)
    assert stray.pst(s, angles="10:30:10").pst.tolist() == from_file.pst.tolist()
    tube = stray.generate_baffle("tube", {"radius_mm": 28.0, "length_mm": 100.0})
    assert tube.triangles > 0 and tube.parts
    assert max(tube.bbox_mm[1]) == pytest.approx(100.0)
    assert stray.pst(fast_scenario, baffle=tube, angles="10:30:10").pst.tolist() == from_file.pst.tolist()
    darker = stray.pst(fast_scenario, angles="30", material=["*=lambertian:0.01"])
    assert darker.scattered[0] < from_file.scattered[2]


def test_gil_released_while_tracing(fast_scenario):
    # A pst on another thread leaves this thread free to run Python the whole time: were the GIL
    # held while tracing, the loop below could not advance until the trace ended.
    import threading
    done = []
    worker = threading.Thread(target=lambda: done.append(
        stray.pst(fast_scenario, rays=50000, angles="0:90:10", method="forward", threads=1)))
    worker.start()
    ticks = 0
    while worker.is_alive():
        ticks += 1
    worker.join()
    assert done and len(done[0]) == 10
    assert ticks > 10000


def test_baffle_export_import_round_trip(tmp_path, fast_scenario):
    # A generated baffle written to OBJ (mm) and read back has the same parts and triangles, and
    # traces (the text round trip moves vertices by rounding only, so the PST agrees to 1 %).
    tube = stray.generate_baffle("tube", {"radius_mm": 28.0, "length_mm": 100.0})
    tube.export(tmp_path / "tube.obj")
    back = stray.import_baffle(tmp_path / "tube.obj")
    assert (back.parts, back.triangles) == (tube.parts, tube.triangles)
    assert back.source.endswith("tube.obj")
    a = stray.pst(fast_scenario, baffle=tube, angles="30", rays=4096)
    b = stray.pst(fast_scenario, baffle=back, angles="30", rays=4096)
    assert b.pst[0] == pytest.approx(a.pst[0], rel=0.01)
    with pytest.raises(stray.InputError):
        stray.import_baffle(tmp_path / "missing.obj")
