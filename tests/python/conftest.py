"""Shared fixtures of the module's tests (tests/python/, run by CTest's python_module entry).

FOPID_TUNE names the built command-line program, whose answers the module must equal bit for bit;
PYTHONPATH holds <build>/python. Both are set by CTest (python/CMakeLists.txt). A missing module,
pytest or program fails the run: nothing here skips.
"""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def fopid_tune():
    path = os.environ.get("FOPID_TUNE")
    assert path and os.access(path, os.X_OK), "FOPID_TUNE must name the built fopid_tune (CTest sets it)"
    return path


@pytest.fixture(scope="session")
def run_cli(fopid_tune):
    """Runs fopid_tune with `args` (and `stdin`), returns the CompletedProcess; the exit status is
    the caller's to check."""
    def run(args, stdin=None):
        return subprocess.run([fopid_tune, *args], input=stdin, capture_output=True, text=True, timeout=600)
    return run


@pytest.fixture(scope="session")
def cli_eval(run_cli):
    """The costs `fopid_tune eval ARGS` answers for the rows of X (one batch line)."""
    def evaluate(X, args=()):
        line = json.dumps([dict(zip(["Kp", "Ki", "Kd", "a", "b"], map(float, row))) for row in X])
        done = run_cli(["eval", "--threads", "2", *args], stdin=line + "\n")
        assert done.returncode == 0, done.stderr
        return [json.loads(answer)["cost"] for answer in done.stdout.splitlines()]
    return evaluate
