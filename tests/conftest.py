"""Shared fixtures: the built FMUs (built once if models/ lacks them) and helpers."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SOURCES = sorted(d.name for d in (ROOT / "fmu_src").iterdir() if (d / f"{d.name}.py").is_file())


def fmu_path(name):
    """models/<name>.fmu, built on first use if `make fmus` has not made it."""
    path = MODELS / f"{name}.fmu"
    if not path.exists():
        subprocess.run([sys.executable, str(ROOT / "build_scripts" / "build_fmus.py"),
                        "--no-validate", name], check=True)
    return path


@pytest.fixture(scope="session")
def fmus():
    """{name: path} of every FMU under fmu_src/, built if missing (the system's FMUs)."""
    return {name: fmu_path(name) for name in SOURCES}


@pytest.fixture(params=SOURCES)
def any_fmu(request):
    """Every FMU whose source folder exists under fmu_src/ (parametrised)."""
    return fmu_path(request.param)


# -- process exit ---------------------------------------------------------------------------
# pythonfmu 0.7.0 keeps a C++ interpreter-state object and a thread per loaded FMU library;
# their static destructors run after Python's finalisation. In a process that has also run
# a Dask LocalCluster, this aborts now and then at exit ("corrupted double-linked list",
# about 1 run in 5 of such a script here), after every test has finished and been
# reported. So the session ends with os._exit and pytest's own exit status: nothing that
# a test checks is skipped, only the native teardown after the summary.
_EXIT_STATUS = [None]


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS[0] = int(exitstatus)


def pytest_unconfigure(config):
    if _EXIT_STATUS[0] is not None and not hasattr(config, "workerinput"):
        import os
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS[0])
