"""fopid.Problem: costs equal `fopid_tune eval`'s (robot, robust) and `simulate --plant`'s bit for
bit, whatever the array's memory order; shapes and dtypes refused clearly; the pygmo face; Python
threads on one Problem."""
import json
import sys
import threading

import numpy as np
import pytest

import fopid

PAPER = [5.7632, 0.005596, 3.296, 0.893, 0.394]


def candidates(problem, n, seed):
    """n points drawn uniformly in the problem's box."""
    rng = np.random.default_rng(seed)
    low, high = (np.array(b) for b in zip(*problem.bounds))
    return low + rng.random((n, 5)) * (high - low)


def test_paper_gains_cost_the_clis_31_3482(cli_eval):
    cost = fopid.Problem(scenario="all").evaluate(np.array([PAPER]))
    assert cost.shape == (1,) and cost.dtype == np.float64
    assert cost[0] == cli_eval([PAPER])[0]
    assert round(cost[0], 4) == 31.3482  # the paper's gains' cost that README and results quote


def test_batch_equals_eval_in_any_memory_order(cli_eval):
    problem = fopid.Problem(scenario="all", threads=2)
    X = candidates(problem, 13, seed=5)  # 13: one full lane group of 8 and a partial one
    expected = cli_eval(X)
    assert problem.evaluate(X).tolist() == expected
    assert problem.evaluate(np.asfortranarray(X)).tolist() == expected
    strided = np.zeros((26, 10))
    strided[::2, ::2] = X  # a view with strides in both axes: read in place
    assert problem.evaluate(strided[::2, ::2]).tolist() == expected
    assert problem.evaluate(X[::-1]).tolist() == expected[::-1]


def test_other_criterion_and_scenarios_equal_eval(cli_eval):
    problem = fopid.Problem(scenario=["circle", "line_disturbed"], criterion="itae", controller="offset_point")
    X = candidates(problem, 5, seed=2)
    assert problem.evaluate(X).tolist() == cli_eval(
        X, ["--scenario", "circle,line_disturbed", "--criterion", "itae", "--controller", "offset_point"])
    assert problem.scenarios == ["circle", "line_disturbed"]


def test_robust_objective_equals_eval(cli_eval):
    problem = fopid.Problem(scenario="circle,line", uncertainty="default", samples=4, risk="cvar:0.75", seed=3)
    X = candidates(problem, 3, seed=9)
    expected = cli_eval(X, ["--scenario", "circle,line", "--uncertainty", "default", "--samples", "4",
                            "--risk", "cvar:0.75", "--seed", "3"])
    assert problem.evaluate(X).tolist() == expected
    nominal = fopid.Problem(scenario="circle,line").evaluate(X)
    assert nominal.tolist() != expected  # the draws change the objective


@pytest.mark.parametrize("plant,task,gains,controller", [
    ("1/(s+1)^3", "setpoint", {"Kp": 1.14, "Ki": 0.454, "Kd": 0, "a": 1, "b": 1}, "fopid"),
    ("66.16*exp(-1.93*s)/(12.72*s^0.5+1)", "both", {"Kp": 0.02, "Ki": 0.01, "Kd": 0.05, "a": 0.9, "b": 0.5}, "fopid"),
    ("fluid_tank", "load", {"Kp": 0.01, "Ti": 5.0, "Td": 0.5, "nu": 0.8, "N": 10.0}, "fopid_series"),
])
def test_plant_cost_equals_simulate_plant(run_cli, tmp_path, plant, task, gains, controller):
    problem = fopid.Problem(plant=plant, task=task, controller=controller)
    assert problem.names == list(gains)
    text = ",".join(f"{k}={v!r}" for k, v in gains.items())
    done = run_cli(["simulate", "--plant", plant, "--task", task, "--controller", controller, "--gains", text,
                    "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    total = json.loads((tmp_path / "metrics.json").read_text())["total_cost"]
    assert problem.evaluate(np.array([list(gains.values())]))[0] == total


def test_plant_bounds_are_tunes_defaults():
    # plant_default_bounds for 1/(s+1)^3: tau = 3 (sum of the time constants), g = |G(j/3)|.
    g = abs(1 / (1j / 3 + 1) ** 3)
    low, high = zip(*fopid.Problem(plant="1/(s+1)^3").bounds)
    assert low == (0, 0, 0, 0.5, 0.5)
    assert high == pytest.approx((10 / g, 10 / (3 * g), 30 / g, 1.5, 1.5), rel=1e-12)


def test_shapes_and_dtypes():
    problem = fopid.Problem(scenario="circle")
    assert problem.evaluate(np.empty((0, 5))).shape == (0,)
    with pytest.raises(ValueError, match=r"X.shape = \(5,\): expected \(n, 5\).*X.reshape\(1, 5\)"):
        problem.evaluate(np.array(PAPER))
    with pytest.raises(ValueError, match=r"X.shape = \(2, 4\): expected \(n, 5\)"):
        problem.evaluate(np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"X.shape = \(1, 1, 5\)"):
        problem.evaluate(np.zeros((1, 1, 5)))
    for dtype in (np.float32, np.int64, np.complex128):
        with pytest.raises(ValueError, match=r"X.dtype = .*: expected float64"):
            problem.evaluate(np.ones((1, 5), dtype=dtype))
    with pytest.raises(ValueError, match=r"expected a NumPy array of shape \(n, 5\) and dtype float64"):
        problem.evaluate([PAPER])
    # eval's rule for gains (check_simulation_gains), naming the row.
    with pytest.raises(ValueError, match=r"X\[1\]: Kp = -1: gains must be >= 0"):
        problem.evaluate(np.array([PAPER, [-1, 0, 0, 1, 1]]))
    with pytest.raises(ValueError, match=r"X\[0\]: Ti = "):
        fopid.Problem(plant="1/(s+1)", controller="fopid_series").evaluate(np.array([[1, 0, 0, 1, 10.0]]))


def test_pygmo_face():
    problem = fopid.Problem(scenario="circle,line")
    X = candidates(problem, 3, seed=4)
    costs = problem.evaluate(X)
    assert problem.fitness(X[1]).tolist() == [costs[1]]
    assert problem.batch_fitness(X.ravel()).tolist() == costs.tolist()
    low, high = problem.get_bounds()
    assert low.tolist() == [0, 0, 0, 0, 0] and high.tolist() == [20, 5, 10, 1, 1]  # the paper's box


def test_python_threads_share_one_problem():
    problem = fopid.Problem(scenario="circle,s_shape", threads=1)
    batches = [candidates(problem, 6, seed=s) for s in range(4)]
    serial = [problem.evaluate(X).tolist() for X in batches]
    answers = [None] * len(batches)

    def work(i):
        for _ in range(3):
            answers[i] = problem.evaluate(batches[i]).tolist()
            assert answers[i] == serial[i]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(batches))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert answers == serial


def test_the_gil_is_released_during_a_batch():
    # With a switch interval far longer than the test, a thread that holds the GIL keeps it until
    # it blocks or releases it: the main thread, waiting for the worker's `started`, can run again
    # before the worker's batch has finished only if evaluate releases the GIL for the batch.
    problem = fopid.Problem(scenario="all", threads=1)
    X = candidates(problem, 160, seed=1)  # some 0.3 s of simulation on one thread
    started, finished = threading.Event(), threading.Event()

    def work():
        started.set()
        problem.evaluate(X)
        finished.set()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker = threading.Thread(target=work)
        worker.start()
        started.wait()
        during_batch = not finished.is_set()
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert during_batch
