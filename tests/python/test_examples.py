"""examples/python/ run, at small budgets, and say what they should."""
import json
import os
import subprocess
import sys

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python")


def run(name, *args, cwd=None):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], capture_output=True, text=True,
                          timeout=600, cwd=cwd, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_tune_robot(tmp_path, run_cli):
    out = run("tune_robot.py", "--budget", "150", "--out", str(tmp_path / "tuned"))
    assert "| Optimal value (ea) |" in out
    # The result file is the command's: `report` reads it.
    report = tmp_path / "report.md"
    assert run_cli(["report", str(tmp_path / "tuned" / "result.json"), "--out", str(report)]).returncode == 0
    assert "| Optimal value (ea) |" in report.read_text()
    files = os.listdir(tmp_path / "tuned")
    assert "paths.png" in files or "circle.csv" in files
    assert json.loads((tmp_path / "tuned" / "result.json").read_text())["budget"] == 150


def test_scipy_vs_ea():
    out = run("scipy_vs_ea.py", "--budget", "200", "--popsize", "4")
    assert "| fopid EA (tune) | 200 |" in out and "| scipy differential_evolution | 200 |" in out


def test_plant_ms():
    out = run("plant_ms.py", "--maxiter", "15")
    assert "(limit 1.4)" in out and "stable True" in out
