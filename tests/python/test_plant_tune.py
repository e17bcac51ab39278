"""fopid.tune(plant=...) and Problem(plant=...) with constraints and uncertainty against
`fopid_tune tune --plant`: the result file byte for byte (but for the command line and wall
times), the gains and cost bit for bit, the costs of Problem.evaluate equal to the command's, and
the command's one-line messages for bad values."""
import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import fopid

LAG3 = "1/(s+1)^3"
DEAD = "exp(-0.5*s)/(s+1)"


def cli_plant_tune(run_cli, tmp_path, args):
    out = tmp_path / "cli.json"
    done = run_cli(["tune", "--quiet", "--threads", "2", "--out", str(out), *args])
    assert done.returncode == 0, done.stderr
    return out.read_text()


def strip(text):
    """The file's lines but its command line and wall times (which differ between two runs)."""
    return [line for line in text.splitlines() if '"command"' not in line and '"wall_seconds"' not in line]


# (the command's flags, the same as fopid.tune's keywords)
JOBS = [
    (["--plant", LAG3, "--fix", "Kd=0,a=1,b=1", "--budget", "200", "--seed", "3"],
     dict(plant=LAG3, fix="Kd=0,a=1,b=1", budget=200, seed=3)),
    # Two optimisers on the whole budget, both tasks, the series form, another criterion.
    (["--plant", "fluid_tank", "--task", "both", "--horizon", "100", "--controller", "fopid_series",
      "--criterion", "ise", "--optimizer", "ea,pso", "--budget", "90", "--seed", "2"],
     dict(plant="fluid_tank", task="both", horizon=100, controller="fopid_series", criterion="ise",
          optimizer="ea,pso", budget=90, seed=2)),
    # The three constraints, a box whose Kp bound binds (bounds_hit).
    (["--plant", LAG3, "--max-sensitivity", "1.6", "--require-stable", "--min-phase-margin", "40",
      "--bounds", "Kp=0:1.2", "--budget", "60", "--seed", "1"],
     dict(plant=LAG3, max_sensitivity=1.6, require_stable=True, min_phase_margin=40, bounds="Kp=0:1.2",
          budget=60, seed=1)),
    # Robust: the risk over training draws of a draw seed, held-out draws.
    (["--plant", DEAD, "--fix", "Kd=0,a=1,b=1", "--uncertainty", "K=0.3,T=0.3,L=0.3",
      "--samples", "4", "--risk", "worst", "--draw-seed", "11", "--validate", "6", "--budget", "45", "--seed", "4"],
     dict(plant=DEAD, fix="Kd=0,a=1,b=1", uncertainty="K=0.3,T=0.3,L=0.3", samples=4,
          risk="worst", draw_seed=11, validate=6, budget=45, seed=4)),
    # Robust with a constraint none of the few candidates meets (infeasible).
    (["--plant", DEAD, "--fix", "Kd=0,a=1,b=1", "--max-sensitivity", "2", "--uncertainty", "K=0.3,T=0.3,L=0.3",
      "--samples", "4", "--risk", "worst", "--draw-seed", "11", "--validate", "6", "--budget", "45", "--seed", "4"],
     dict(plant=DEAD, fix="Kd=0,a=1,b=1", max_sensitivity=2, uncertainty="K=0.3,T=0.3,L=0.3", samples=4,
          risk="worst", draw_seed=11, validate=6, budget=45, seed=4)),
]


@pytest.mark.parametrize("flags,kwargs", JOBS, ids=["fix", "two-optimizers-series", "constraints", "robust", "robust-constrained"])
def test_plant_tune_equals_the_cli_byte_for_byte(run_cli, tmp_path, flags, kwargs):
    text = cli_plant_tune(run_cli, tmp_path, flags)
    result = fopid.tune(threads=2, **kwargs)
    assert strip(result.to_json()) == strip(text)
    cli = json.loads(text)
    best = cli["runs"][cli["best_run"]]
    assert result.cost == best["best_cost"]  # bit for bit (JSON keeps 17 digits)
    assert result.gains == best["gains"] == cli["gains"]
    assert result.evaluations == best["evaluations"] == kwargs["budget"]
    assert result.feasible == cli["feasible"] and result.bounds_hit == cli["bounds_hit"]
    assert list(result.gains) == (["Kp", "Ti", "Td", "nu", "N"] if "controller" in kwargs else
                                  ["Kp", "Ki", "Kd", "a", "b"])
    assert result.history["best_cost"][-1] == result.cost


def test_plant_result_says_what_the_gains_cannot_do(run_cli, tmp_path):
    # A box too small to meet Ms 1.2 on the dead-time lag: infeasible, and Kp on its lower bound.
    flags = ["--plant", "exp(-1*s)/(s+1)", "--horizon", "1.5", "--fix", "Ki=0,Kd=0,a=1,b=1", "--bounds", "Kp=5:6",
             "--max-sensitivity", "1.2", "--budget", "30", "--seed", "1"]
    done = run_cli(["tune", "--threads", "2", "--out", str(tmp_path / "cli.json"), *flags])
    assert done.returncode == 0, done.stderr
    result = fopid.tune(plant="exp(-1*s)/(s+1)", horizon=1.5, fix="Ki=0,Kd=0,a=1,b=1", bounds="Kp=5:6",
                        max_sensitivity=1.2, budget=30, seed=1, threads=2)
    assert result.feasible is False
    assert any(w.startswith("no candidate met the constraints (--max-sensitivity 1.2") for w in result.warnings)
    # Every warning the command prints, in its order.
    assert ["Warning: " + w for w in result.warnings] == [l for l in done.stdout.splitlines() if l.startswith("Warning: ")]
    assert result.table1() in done.stdout  # the tables and warnings as the command prints them


def test_problem_costs_equal_the_clis_tuning_with_constraints_and_uncertainty(run_cli, tmp_path):
    # The optimum's cost in tune --plant's file is what Problem.evaluate gives its gains, bit for bit.
    for flags, kwargs in JOBS[2:]:
        cli = json.loads(cli_plant_tune(run_cli, tmp_path, flags))
        settings = {k: v for k, v in kwargs.items() if k not in ("fix", "bounds", "budget", "validate")}
        problem = fopid.Problem(threads=2, **settings)
        best = cli["runs"][cli["best_run"]]
        x = np.array([[best["gains"][name] for name in problem.names]])
        assert problem.evaluate(x)[0] == best["best_cost"]
        if "uncertainty" in kwargs and cli["feasible"]:
            # The worst of the training draws' costs the file records.
            assert best["best_cost"] == max(cli["robust"]["training_costs"])


def test_the_constraint_charges_the_sensitivity_peak():
    # A candidate that breaks Ms costs ceiling + 1 + (Ms / max Ms - 1): between two limits the costs
    # differ by Ms (1/1.2 - 1/1.3), Ms the continuous loop's peak analyze reports.
    gains = {"Kp": 3.0, "Ki": 1.0, "Kd": 1.0, "a": 0.9, "b": 1.1}
    x = np.array([[gains[k] for k in ("Kp", "Ki", "Kd", "a", "b")]])
    ms = fopid.analyze(gains, plant=LAG3)["margins"]["continuous"]["max_sensitivity"]
    assert ms > 1.3
    low = fopid.Problem(plant=LAG3, max_sensitivity=1.2).evaluate(x)[0]
    high = fopid.Problem(plant=LAG3, max_sensitivity=1.3).evaluate(x)[0]
    free = fopid.Problem(plant=LAG3).evaluate(x)[0]
    assert low - high == pytest.approx(ms * (1 / 1.2 - 1 / 1.3), rel=2e-3)
    assert high > free + 1
    # A candidate that keeps them costs what it costs without them.
    y = np.array([[0.5, 0.1, 0, 1, 1]])
    assert fopid.Problem(plant=LAG3, max_sensitivity=1.6, require_stable=True, min_phase_margin=40).evaluate(y)[0] == \
        fopid.Problem(plant=LAG3).evaluate(y)[0]


def test_robust_problem_depends_on_the_draw_seed_and_risk():
    x = np.array([[1.0, 0.5, 0, 1, 1]])
    base = dict(plant=DEAD, uncertainty="K=0.3,T=0.3,L=0.3", samples=5)
    worst = fopid.Problem(risk="worst", **base).evaluate(x)[0]
    mean = fopid.Problem(risk="mean", **base).evaluate(x)[0]
    assert worst > mean > 0
    # draw_seed defaults to seed.
    assert fopid.Problem(seed=3, **base).evaluate(x)[0] == fopid.Problem(seed=9, draw_seed=3, **base).evaluate(x)[0]
    assert fopid.Problem(seed=3, **base).evaluate(x)[0] != fopid.Problem(seed=4, **base).evaluate(x)[0]


def test_a_callback_stops_a_plant_tuning():
    seen = []

    def callback(state):
        seen.append(state["evaluations"])
        return len(seen) == 2

    result = fopid.tune(plant=LAG3, budget=3000, seed=1, callback=callback, threads=1)
    assert result.stop_reason == "interrupted" and result.interrupted
    assert result.evaluations == seen[-1] < 3000
    record = json.loads(result.to_json())
    assert record["runs"][0]["stop_reason"] == "interrupted" and record["runs"][0]["evaluations"] == seen[-1]


def test_a_callback_stop_keeps_the_held_out_draws_and_runs_no_further_optimiser():
    result = fopid.tune(plant=DEAD, uncertainty="K=0.3", samples=2, validate=5, optimizer="ea,pso", budget=3000,
                        callback=lambda state: True, threads=1)
    record = json.loads(result.to_json())
    assert [run["optimizer"] for run in record["runs"]] == ["ea"] and result.stop_reason == "interrupted"
    assert record["robust"]["validation"]["draws"] == 5  # the stopped search's optimum still validated


def test_ctrl_c_stops_a_plant_tuning_with_keyboard_interrupt():
    script = textwrap.dedent("""
        import os, signal, threading, fopid
        threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            fopid.tune(plant="fluid_tank", task="both", horizon=300, budget=1_000_000, threads=1)
            print("returned")
        except KeyboardInterrupt:
            print("KeyboardInterrupt")
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["KeyboardInterrupt"]


BAD = [  # (fopid.tune's keywords, the command's flags): the same rule, the flag named as the argument
    (dict(max_sensitivity=0.5), ["--max-sensitivity", "0.5"]),
    (dict(min_phase_margin=100), ["--min-phase-margin", "100"]),
    (dict(uncertainty="Q=0.2"), ["--uncertainty", "Q=0.2"]),
    (dict(uncertainty="K=0.2", risk="foo"), ["--uncertainty", "K=0.2", "--risk", "foo"]),
    (dict(bounds="Kp=3:1"), ["--bounds", "Kp=3:1"]),
    (dict(fix="Ti=1"), ["--fix", "Ti=1"]),
    (dict(optimizer="nope"), ["--optimizer", "nope"]),
]


@pytest.mark.parametrize("kwargs,flags", BAD, ids=[b[1][-2] for b in BAD])
def test_bad_plant_arguments_are_the_clis_one_line_errors(run_cli, kwargs, flags):
    with pytest.raises(ValueError) as error:
        fopid.tune(plant=LAG3, budget=30, **kwargs)
    done = run_cli(["tune", "--plant", LAG3, "--budget", "30", *flags, "--out", os.devnull])
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1
    flag = flags[-2]
    cli = done.stderr.strip().removeprefix("fopid_tune: ").replace(flag, flag[2:].replace("-", "_"))
    assert str(error.value) == cli
    if set(kwargs) & {"uncertainty", "max_sensitivity", "min_phase_margin"}:
        with pytest.raises(ValueError) as error:
            fopid.Problem(plant=LAG3, **kwargs)
        assert str(error.value) == cli


def test_plant_arguments_refused_where_they_mean_nothing():
    with pytest.raises(ValueError, match=r"draw_seed = 3: only used with uncertainty"):
        fopid.tune(plant=LAG3, draw_seed=3, budget=30)
    with pytest.raises(ValueError, match=r"max_sensitivity = 1.4: an argument of a plant's tuning, only used with plant"):
        fopid.tune(scenario="circle", max_sensitivity=1.4, budget=30)
    with pytest.raises(ValueError, match=r"require_stable = True: an argument of a plant's tuning"):
        fopid.Problem(scenario="circle", require_stable=True)
    with pytest.raises(ValueError, match=r"verdict_thresholds = 'sensitivity=3': the robot's deployability verdict"):
        fopid.simulate({"Kp": 1, "Ki": 0, "Kd": 0, "a": 1, "b": 1}, plant=LAG3, verdict_thresholds="sensitivity=3")
