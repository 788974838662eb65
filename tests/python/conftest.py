"""Shared fixtures of the Python module's tests: the executable the CLI comparisons run (STRAY_EXE,
set by ctest; else build/app/stray beside the checkout), the source folder and the fast scenario
of the end-to-end tests (tests/cli/scenarios/fast_starmapper.toml: a bare tube, 2000 adjoint
paths, 2 x 2 albedo cases)."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("STRAY_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def stray_exe():
    exe = pathlib.Path(os.environ.get("STRAY_EXE", SOURCE_DIR / "build" / "app" / "stray"))
    if not exe.exists():
        pytest.skip(f"{exe}: the stray executable is not built")
    return str(exe)


@pytest.fixture(scope="session")
def fast_scenario():
    return str(SOURCE_DIR / "tests" / "cli" / "scenarios" / "fast_starmapper.toml")


@pytest.fixture(scope="session")
def cli(stray_exe):
    """cli(*args) -> CompletedProcess of the executable (text, stdout and stderr captured)."""
    def run(*args, check=True):
        p = subprocess.run([stray_exe, *map(str, args)], capture_output=True, text=True, timeout=120)
        if check and p.returncode != 0:
            raise AssertionError(f"stray {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p
    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args, "--json").stdout)
