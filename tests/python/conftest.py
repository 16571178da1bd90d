"""pytest set-up of the Python API tests (ctest `python.api`, `python.example`).

ctest sets PYTHONPATH to BUILD/python (the assembled package) and GRANMOD_EXE to the CLI, so
`import granmod` is the module of the same build; the packings are small (a few hundred disks)
so that the whole suite runs in seconds.
"""

import json
import os
import subprocess

import pytest

import granmod


def pytest_report_header(config):
    return f"granmod {granmod.__version__} from {os.path.dirname(granmod.__file__)}"


@pytest.fixture(scope="session")
def granmod_exe():
    exe = os.environ.get("GRANMOD_EXE")
    if not exe or not os.path.exists(exe):
        pytest.skip("GRANMOD_EXE (the granmod CLI) is not set; run through ctest")
    return exe


@pytest.fixture(scope="session")
def run_cli(granmod_exe):
    """Runs `granmod ARGS...`; returns the parsed JSON file when `json_out` is given."""

    def run(*args, json_out=None):
        proc = subprocess.run([granmod_exe, *map(str, args)], capture_output=True, text=True,
                              timeout=300)
        assert proc.returncode == 0, proc.stderr
        if json_out is None:
            return proc
        with open(json_out, encoding="utf-8") as f:
            return json.load(f)

    return run


@pytest.fixture(scope="session")
def prepared():
    """A frictionless packing of 400 disks at Gamma_lb = 4.5 (about a second)."""
    return granmod.prepare(particles=400, target_coordination=4.5, seed=3)


@pytest.fixture(scope="session")
def prepared_file(prepared, tmp_path_factory):
    path = tmp_path_factory.mktemp("packing") / "prepared.gmp"
    prepared.save(path)
    return path
