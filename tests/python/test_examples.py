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


def test_plant_ms(tmp_path, run_cli):
    out = run("plant_ms.py", "--budget", "200", "--out", str(tmp_path / "plant.json"))
    assert "| fopid.tune (ea) | 200 |" in out and "| scipy differential_evolution | 200 |" in out
    # The tune's Ms keeps the limit; its result file is the command's (report reads it).
    ea = next(line for line in out.splitlines() if line.startswith("| fopid.tune (ea) |")).split("|")
    assert float(ea[4]) <= 1.4
    record = json.loads((tmp_path / "plant.json").read_text())
    assert record["max_sensitivity"] == 1.4 and record["feasible"] is True
    assert run_cli(["report", str(tmp_path / "plant.json"), "--out", str(tmp_path / "plant.md")]).returncode == 0
