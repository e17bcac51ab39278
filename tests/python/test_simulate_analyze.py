"""fopid.simulate and fopid.analyze against `fopid_tune simulate` and `analyze` (robot and plant),
and the catalogue: scenarios, paper_gains, read_result's errors."""
import csv
import json

import numpy as np
import pytest

import fopid

PLANT_GAINS = {"Kp": 1.14, "Ki": 0.454, "Kd": 0, "a": 1, "b": 1}
PLANT_TEXT = "Kp=1.14,Ki=0.454,Kd=0,a=1,b=1"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_robot_simulation_equals_simulate(run_cli, tmp_path):
    done = run_cli(["simulate", "--scenario", "circle,line_disturbed", "--gains", "paper", "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    cli = json.loads((tmp_path / "metrics.json").read_text())
    ours = fopid.simulate("paper", scenario=["circle", "line_disturbed"])
    assert ours["metrics"] == cli  # with the deployability verdict
    assert ours["text"] == done.stdout  # the table and the verdict as the command prints them
    # The paper's gains are not deployable: their box check (Ki on its lower bound in the paper's
    # box) and margins fail, and every failed check is a warning.
    verdict = cli["deployability"]
    failed = [c["name"] for c in verdict["checks"] if not c["ok"]]
    assert verdict["verdict"] == "not deployable" and "inside the box" in failed and "discrete Ms" in failed
    assert len(ours["warnings"]) == len(failed)
    assert all(w.startswith(name + ": ") for w, name in zip(ours["warnings"], failed))
    for sid in ("circle", "line_disturbed"):
        header, rows = read_csv(tmp_path / f"{sid}.csv")
        run = ours["runs"][sid]
        columns = np.column_stack([run["t"], run["reference"], run["state"], run["error"], run["velocity"],
                                   run["control"]])
        assert header[:14] == "t,x_d,y_d,theta_d,x,y,theta,e_x,e_y,e_theta,v,omega,tau_R,tau_L".split(",")
        assert columns.shape == (len(rows), 14)
        # The CSV's 10 significant digits, digit for digit.
        assert [["%.10g" % v for v in row] for row in columns] == [row[:14] for row in rows]


def test_plant_simulation_equals_simulate_plant(run_cli, tmp_path):
    plant = "exp(-0.4286*s)/(s+1)"
    done = run_cli(["simulate", "--plant", plant, "--task", "both", "--gains", PLANT_TEXT, "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    cli = json.loads((tmp_path / "metrics.json").read_text())
    ours = fopid.simulate(PLANT_GAINS, plant=plant, task="both")
    assert ours["metrics"] == cli
    for task in ("setpoint", "load"):
        _, rows = read_csv(tmp_path / f"{task}.csv")
        run = ours["runs"][task]
        got = np.column_stack([run["t"], run["reference"], run["state"], run["error"], run["control"], run["load"]])
        assert got.tolist() == [[float(v) for v in row] for row in rows]  # 17 digits: every bit


def test_verdict_of_given_gains_and_thresholds_equals_simulate(run_cli, tmp_path):
    # Gains given as numbers have no box (no check "inside the box"); --verdict-thresholds moves a limit.
    gains = "Kp=5.7632,Ki=0.005596,Kd=3.296,a=0.893,b=0.394"
    done = run_cli(["simulate", "--scenario", "circle", "--gains", gains, "--verdict-thresholds", "sensitivity=12",
                    "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    cli = json.loads((tmp_path / "metrics.json").read_text())
    ours = fopid.simulate(gains, scenario="circle", verdict_thresholds="sensitivity=12")
    assert ours["metrics"]["deployability"] == cli["deployability"] and ours["text"] == done.stdout
    names = [c["name"] for c in cli["deployability"]["checks"]]
    assert "inside the box" not in names
    assert next(c for c in cli["deployability"]["checks"] if c["name"] == "discrete Ms")["ok"]  # 9.955 < 12
    with pytest.raises(ValueError, match=r"^verdict_thresholds sensitivity = 0.5: must be in \(1, 1000\]"):
        fopid.simulate("paper", scenario="circle", verdict_thresholds="sensitivity=0.5")


def test_plant_warnings_equal_simulate_plant(run_cli):
    # P control of a dead-time lag that does not settle within its horizon: the command's warning.
    plant, gains = "exp(-1*s)/(s+1)", "Kp=5,Ki=0,Kd=0,a=1,b=1"
    done = run_cli(["simulate", "--plant", plant, "--horizon", "3", "--gains", gains])
    assert done.returncode == 0, done.stderr
    ours = fopid.simulate(gains, plant=plant, horizon=3)
    assert ours["text"] == done.stdout
    assert ["Warning: " + w for w in ours["warnings"]] == [l for l in done.stdout.splitlines() if l.startswith("Warning: ")]
    assert any("did not settle" in w for w in ours["warnings"])
    assert fopid.simulate(PLANT_GAINS, plant="exp(-0.4286*s)/(s+1)", horizon=40)["warnings"] == []


def test_plant_margins_equal_analyze(run_cli, tmp_path):
    out = tmp_path / "analysis.json"
    done = run_cli(["analyze", "--plant", "1/(s+1)^3", "--gains", PLANT_TEXT, "--out", str(out)])
    assert done.returncode == 0, done.stderr
    cli = json.loads(out.read_text())
    ours = fopid.analyze(PLANT_GAINS, plant="1/(s+1)^3")
    assert ours["margins"] == cli["margins"]
    assert ours["margins"]["continuous"]["stable"] is True


def test_robot_margins_equal_analyze(run_cli, tmp_path):
    out = tmp_path / "analysis.json"
    done = run_cli(["analyze", "--scenario", "circle", "--gains", "paper", "--probe-horizon", "200", "--threads", "2",
                    "--out", str(out)])
    assert done.returncode == 0, done.stderr
    cli = json.loads(out.read_text())
    ours = fopid.analyze("paper", scenario="circle", probe_horizon=200, threads=2)
    assert ours["margins"] == cli["margins"] and ours["probes"] == cli["probes"]


def test_catalogue():
    assert fopid.scenarios() == ["circle", "s_shape", "lemniscate", "line", "line_disturbed"]
    assert fopid.paper_gains == {"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394}
    by_value = fopid.simulate(fopid.paper_gains, scenario="circle")["metrics"]
    by_name = fopid.simulate("paper", scenario="circle")["metrics"]
    # The same runs; only "paper" names a search box, so only its verdict checks the box.
    checks = lambda m: [c["name"] for c in m.pop("deployability")["checks"]]
    assert checks(by_name) == ["inside the box"] + checks(by_value)
    assert by_value == by_name


def test_errors(tmp_path):
    with pytest.raises(OSError, match="file not found"):
        fopid.read_result(tmp_path / "missing.json")
    with pytest.raises(OSError):
        fopid.read_result(tmp_path)  # a folder
    (tmp_path / "not_a_result.json").write_text('{"Kp": 1}')
    with pytest.raises(ValueError, match="not_a_result.json"):
        fopid.read_result(tmp_path / "not_a_result.json")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        fopid.read_result(tmp_path / "broken.json")
    with pytest.raises(ValueError, match=r"gains Kp = -1: gains must be >= 0"):
        fopid.simulate({"Kp": -1, "Ki": 0, "Kd": 0, "a": 1, "b": 1}, scenario="circle")
    with pytest.raises(ValueError, match=r'unknown gain "Ti" of fopid'):
        fopid.simulate({"Kp": 1, "Ti": 1, "Kd": 0, "a": 1, "b": 1}, plant="1/(s+1)")
    with pytest.raises(ValueError, match=r"plant"):
        fopid.simulate(PLANT_GAINS, plant="1/(s+")  # the parser names the column
    with pytest.raises(ValueError, match=r"task = 'load': an argument of a plant's loop, only used with plant"):
        fopid.Problem(scenario="circle", task="load")
    with pytest.raises(ValueError, match=r"scenario = 'circle': an argument of the robot, not used with plant"):
        fopid.Problem(scenario="circle", plant="1/(s+1)")
    with pytest.raises(ValueError, match=r'uncertainty = "nope"'):
        fopid.Problem(uncertainty="nope")
