"""fopid.tune: the CLI's result bit for bit, the callback's stop, Ctrl-C; SciPy's differential
evolution on Problem.evaluate reaching the EA's optimum."""
import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from scipy.optimize import differential_evolution

import fopid

OPTIMUM = 12.32467  # `fopid_tune --scenario all --budget 4000` (seed 1): README, results/


def without(record, keys=("command", "wall_seconds")):
    """The record without the keys that differ between two runs of one job (its command line, times)."""
    if isinstance(record, dict):
        return {k: without(v, keys) for k, v in record.items() if k not in keys}
    if isinstance(record, list):
        return [without(v, keys) for v in record]
    return record


def cli_tune(run_cli, tmp_path, args):
    out = tmp_path / "cli.json"
    done = run_cli(["tune", "--quiet", "--threads", "2", "--out", str(out), *args])
    assert done.returncode == 0, done.stderr
    return out.read_text(), done.stdout


def test_main_job_equals_the_cli_bit_for_bit(run_cli, tmp_path):
    text, stdout = cli_tune(run_cli, tmp_path, ["--scenario", "all", "--budget", "4000", "--seed", "1"])
    result = fopid.tune(scenario="all", budget=4000, seed=1, threads=2)
    assert round(result.cost, 5) == OPTIMUM
    cli = json.loads(text)
    assert without(json.loads(result.to_json())) == without(cli)
    # Byte for byte but for the command line and the wall times.
    strip = lambda t: [line for line in t.splitlines() if '"command"' not in line and '"wall_seconds"' not in line]
    assert strip(result.to_json()) == strip(text)
    assert result.gains == cli["runs"][0]["best_gains"] == cli["table1"]["optimal"]
    assert result.cost == cli["runs"][0]["best_cost"]
    assert result.table1() in stdout  # Table 1 as the command prints it
    # The history: improvements only, ending at the optimum.
    h = result.history
    assert h["best_cost"][-1] == result.cost and np.all(np.diff(h["best_cost"]) <= 0)
    assert h["point"].shape == (len(h["evaluation"]), 5) and h["evaluation"][-1] <= 4000
    assert result.generations["evaluations"][-1] == 4000
    # read_result reads the command's file as the module's.
    (tmp_path / "py.json").write_text(result.to_json())
    assert without(fopid.read_result(tmp_path / "py.json")) == without(cli)


def test_fixed_orders_and_bounds_equal_the_cli(run_cli, tmp_path):
    args = ["--scenario", "circle,line", "--budget", "300", "--seed", "7", "--fix", "a=1,b=1", "--bounds", "Kp=0:10"]
    text, _ = cli_tune(run_cli, tmp_path, args)
    result = fopid.tune(scenario="circle,line", budget=300, seed=7, fix="a=1,b=1", bounds="Kp=0:10", threads=2)
    assert without(json.loads(result.to_json())) == without(json.loads(text))
    assert result.gains["a"] == 1 and result.gains["b"] == 1 and result.gains["Kp"] <= 10


def test_robust_job_equals_the_cli(run_cli, tmp_path):
    args = ["--scenario", "circle", "--uncertainty", "default", "--samples", "2", "--validate", "10", "--budget", "60"]
    text, _ = cli_tune(run_cli, tmp_path, args)
    result = fopid.tune(scenario="circle", uncertainty="default", samples=2, validate=10, budget=60, threads=2)
    cli = json.loads(text)
    assert without(json.loads(result.to_json())) == without(cli)
    assert cli["robust"]["validation"]["draws"] == 10  # validated on held-out draws, as the command


def test_callback_sees_every_generation_and_stops_the_run():
    seen = []

    def callback(state):
        seen.append((state["generation"], state["evaluations"], state["best_cost"]))
        return state["generation"] == 2  # stop after the third generation

    result = fopid.tune(scenario="circle", budget=4000, seed=1, callback=callback)
    assert [g for g, _, _ in seen] == [0, 1, 2]
    assert [e for _, e, _ in seen] == [15, 30, 45]  # the EA's population of 15 (paper_run_options)
    assert result.interrupted and result.evaluations == 45
    assert result.cost == seen[-1][2]
    assert json.loads(result.to_json())["runs"][0]["stop_reason"] == "interrupted"


def test_callback_error_propagates():
    def callback(state):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        fopid.tune(scenario="circle", budget=200, callback=callback)


def test_ctrl_c_returns_the_best_so_far(tmp_path):
    # SIGINT to the process while a long run goes on: the run stops after its batch and returns.
    script = textwrap.dedent("""
        import os, signal, threading, time, fopid
        timer = threading.Timer(2.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        start = time.monotonic()
        r = fopid.tune(scenario="all", budget=1_000_000, seed=1, threads=1)
        print(r.interrupted, r.evaluations < 1_000_000, r.stop_reason, round(time.monotonic() - start))
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    interrupted, partial, reason, _seconds = done.stdout.split()
    assert (interrupted, partial, reason) == ("True", "True", "interrupted")


def test_bad_values_are_value_errors_with_the_clis_rule(run_cli):
    for kwargs, flag, value in [({"budget": 0}, "--budget", "0"), ({"optimizer": "nope"}, "--optimizer", "nope"),
                                ({"bounds": "Kp=3:1"}, "--bounds", "Kp=3:1")]:
        with pytest.raises(ValueError) as error:
            fopid.tune(scenario="circle", **kwargs)
        assert "\n" not in str(error.value)
        done = run_cli(["tune", "--scenario", "circle", flag, value, "--out", os.devnull])
        assert done.returncode == 2
    with pytest.raises(ValueError, match=r'criterion = "foo": unknown criterion \(expected one of: iae, ise, itae, itse\)'):
        fopid.tune(criterion="foo")
    cli = run_cli(["tune", "--criterion", "foo"]).stderr
    assert 'unknown criterion (expected one of: iae, ise, itae, itse)' in cli


def test_scipy_differential_evolution_reaches_the_optimum():
    # 50 candidates (popsize 10 x 5) a generation, 60 generations after the first: 3050
    # evaluations, fewer than the EA's 4000; SciPy hands the whole population over at once.
    problem = fopid.Problem(scenario="all", threads=2)
    found = differential_evolution(lambda X: problem.evaluate(X.T), problem.bounds, vectorized=True,
                                   updating="deferred", popsize=10, maxiter=60, seed=2, polish=False, tol=0,
                                   init="sobol")
    assert abs(found.fun - OPTIMUM) / OPTIMUM < 1e-3
    assert problem.evaluate(found.x.reshape(1, 5))[0] == found.fun
