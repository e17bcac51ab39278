"""fopid-tune's engine from Python: fractional-order PID tuning, simulation and loop analysis.

The paper's robot and any transfer-function plant, on the C++ library the ``fopid_tune`` command
runs: every cost, result and margin here is the command's bit for bit (docs/python.md).

    >>> import fopid, numpy as np
    >>> p = fopid.Problem(scenario="all")
    >>> p.evaluate(np.array([[5.7632, 0.005596, 3.296, 0.893, 0.394]]))
    array([31.3482...])
"""
import json as _json

import numpy as _np

from ._fopid import __version__, paper_gains, paper_initial_gains, scenarios
from . import _fopid

__all__ = ["Problem", "Result", "tune", "simulate", "analyze", "read_result", "scenarios", "paper_gains",
           "paper_initial_gains", "__version__"]


def _model(scenario=None, plant=None, task=None, horizon=None, sample_time=None, criterion="iae",
           fractional=None, controller=None, lookahead=None, derivative_filter=None, latency=None,
           error_cap=None, uncertainty=None):
    """The loop's arguments as python/src/model_choice.hpp reads them."""
    if plant is not None and task is None:
        task = "setpoint"
    return dict(scenario=scenario, plant=plant, task=task, horizon=horizon, sample_time=sample_time,
                criterion=criterion, fractional=fractional, controller=controller, lookahead=lookahead,
                derivative_filter=derivative_filter, latency=latency, error_cap=error_cap,
                uncertainty=uncertainty)


def _selector(scenario):
    if scenario is None:
        return "all"
    return scenario if isinstance(scenario, str) else ",".join(scenario)


class Problem:
    """The cost `fopid_tune tune` minimises, for batches of candidate gains.

    Robot: ``Problem(scenario="all" | "circle,line" | [...], criterion="iae", controller="paper",
    fractional=None, uncertainty=None, samples=16, risk="cvar:0.9", seed=1, threads=0, bounds=None)``;
    with ``uncertainty`` ("default", a file) the cost is the robust objective over `samples` training
    draws of `seed`, as ``fopid_tune eval --uncertainty``. Plant: ``Problem(plant="1/(s+1)^3",
    task="setpoint" | "load" | "both", controller="fopid" | "fopid_series", max_sensitivity=None, ...)``,
    the cost of ``fopid_tune tune --plant``.

    ``evaluate(X)`` takes an (n, 5) float64 array (C or Fortran order, read in place), one row per
    candidate in the order of ``names``, and returns the (n,) costs; the batch runs on the library's
    threads with the GIL released, so Python threads may call it on one Problem at once (nothing a
    call changes is shared). The box ``bounds`` (``tune``'s) is not enforced: any gains the command's
    ``eval`` takes are evaluated.
    """

    def __init__(self, scenario=None, *, plant=None, task=None, horizon=None, sample_time=None,
                 criterion="iae", controller=None, fractional=None, lookahead=None,
                 derivative_filter=None, latency=None, error_cap=None, uncertainty=None, samples=16,
                 risk="cvar:0.9", seed=1, threads=0, bounds=None, max_sensitivity=None):
        arguments = _model(scenario, plant, task, horizon, sample_time, criterion, fractional, controller,
                           lookahead, derivative_filter, latency, error_cap, uncertainty)
        arguments.update(samples=samples, risk=risk, seed=seed, threads=threads, bounds=bounds,
                         max_sensitivity=max_sensitivity)
        self._problem = _fopid._Problem(arguments)

    def evaluate(self, X):
        """The (n,) costs of the (n, 5) float64 array X of candidates."""
        return self._problem.evaluate(X)

    __call__ = evaluate

    @property
    def bounds(self):
        """The box of ``tune``: [(low, high)] * 5 in the order of ``names`` (scipy.optimize's form)."""
        return self._problem.bounds

    @property
    def names(self):
        """The five parameters' names: Kp, Ki, Kd, a, b (fopid_series: Kp, Ti, Td, nu, N)."""
        return list(self._problem.names)

    @property
    def scenarios(self):
        """The scenario ids (robot) or tasks (plant) whose costs add up to a candidate's."""
        return list(self._problem.scenarios)

    # pygmo's user-defined problem
    def fitness(self, x):
        """[cost] of one candidate x (5 numbers)."""
        return self.evaluate(_np.asarray(x, dtype=float).reshape(1, 5))

    def get_bounds(self):
        """(lower, upper) arrays of the box."""
        return self._problem.get_bounds()

    def batch_fitness(self, dvs):
        """The costs of the candidates of the flat array dvs (n * 5 numbers), flat."""
        return self.evaluate(_np.asarray(dvs, dtype=float).reshape(-1, 5))

    def get_name(self):
        return "fopid-tune " + ("plant" if self._problem.is_plant else "robot") + " problem"


class Result:
    """A tuning result: ``gains`` (dict), ``cost``, ``history`` and ``generations`` (dicts of NumPy
    arrays: the best run's improvements and per-generation statistics), ``interrupted``,
    ``to_json()`` (the command's result file), ``table1()`` (its Table 1 and verdict text)."""

    def __init__(self, raw):
        self._json = raw["json"]
        self._table1 = raw["table1"]
        self.gains = dict(raw["gains"])
        self.cost = raw["cost"]
        self.optimizer = raw["optimizer"]
        self.evaluations = raw["evaluations"]
        self.stop_reason = raw["stop_reason"]
        self.interrupted = raw["interrupted"]
        self.history = dict(raw["history"])
        self.generations = dict(raw["generations"])
        self.warnings = list(raw["warnings"])

    def to_json(self):
        """The result file `fopid_tune tune --out` writes, byte for byte (but for its command line and
        wall times)."""
        return self._json

    def to_dict(self):
        return _json.loads(self._json)

    def table1(self):
        """Table 1 (paper, initial, this run) as Markdown, as ``tune`` prints it."""
        return self._table1

    def save(self, path):
        """Writes ``to_json()`` to `path` (a file `fopid_tune report`, `plot` and `export` read)."""
        with open(path, "w", encoding="utf-8") as out:
            out.write(self._json)

    def __repr__(self):
        gains = ", ".join(f"{k}={v:.6g}" for k, v in self.gains.items())
        return f"Result(cost={self.cost:.6g}, {gains}{', interrupted' if self.interrupted else ''})"


def tune(scenario="all", *, budget=4000, seed=1, optimizer="ea", callback=None, criterion="iae",
         controller=None, fractional=None, lookahead=None, derivative_filter=None, latency=None,
         error_cap=None, uncertainty=None, samples=16, risk="cvar:0.9", validate=1000, population=0,
         threads=0, bounds=None, fix=None, initial="initial"):
    """Tune the robot's gains as ``fopid_tune tune`` does, with the same result for the same seed.

    ``callback(state)`` is called after every generation with a dict (optimizer, generation,
    evaluations, best_cost, median_cost, worst_cost, best_point); a true return stops the run.
    Ctrl-C (KeyboardInterrupt) stops it after the batch in progress; the best found so far is
    returned with ``interrupted`` True (KeyboardInterrupt is raised only if nothing was evaluated).
    """
    arguments = _model(scenario, None, None, None, None, criterion, fractional, controller, lookahead,
                       derivative_filter, latency, error_cap, uncertainty)
    arguments.update(budget=budget, seed=seed, optimizer=optimizer, callback=callback, samples=samples,
                     risk=risk, validate=validate, population=population, threads=threads, bounds=bounds,
                     fix=fix, initial=initial,
                     command=f"fopid.tune(scenario={scenario!r}, budget={budget}, seed={seed}, optimizer={optimizer!r})")
    return Result(_fopid._tune(arguments))


def simulate(gains="paper", scenario=None, *, plant=None, task=None, horizon=None, sample_time=None,
             criterion="iae", controller=None, fractional=None, lookahead=None, derivative_filter=None,
             latency=None, error_cap=None):
    """The closed loop of `gains` as ``fopid_tune simulate`` runs it.

    Returns ``{"runs": {id: {"t", "reference", "state", "error", "control", ...}}, "metrics": ...}``:
    per scenario (robot; reference, state and error are (n, 3) arrays of x, y, theta, control (n, 2)
    the wheel torques) or task (plant; (n,) arrays of r, y, e, u and the load d), and the dict the
    command writes to metrics.json (without its deployability verdict). Robot gains: a dict, five
    numbers or the command's --gains text ("paper"); a plant's: a dict of its form's names.
    """
    arguments = _model(scenario, plant, task, horizon, sample_time, criterion, fractional, controller,
                       lookahead, derivative_filter, latency, error_cap, None)
    arguments["scenario_selector"] = _selector(scenario)
    raw = _fopid._simulate(gains, arguments)
    return {"runs": {k: dict(v) for k, v in raw["runs"].items()}, "metrics": _json.loads(raw["metrics_json"])}


def analyze(gains="paper", scenario=None, *, plant=None, horizon=None, sample_time=None, controller=None,
            fractional=None, lookahead=None, derivative_filter=None, latency=None, probes=True,
            probe_horizon=3600.0, threads=0):
    """The loop margins of ``fopid_tune analyze``: ``{"margins": {"continuous": ..., "discrete": ...}}``
    and, for the robot with ``probes``, the long-horizon ``"probes"`` of every scenario."""
    arguments = _model(scenario, plant, None, horizon, sample_time, "iae", fractional, controller, lookahead,
                       derivative_filter, latency, None, None)
    arguments.update(probes=probes, probe_horizon=probe_horizon, threads=threads)
    return _json.loads(_fopid._analyze(gains, arguments))


def read_result(path):
    """A result file of ``fopid_tune tune`` as a dict, checked by the reader ``report`` uses: OSError
    if it cannot be read, ValueError (one line) if it is not a valid result file."""
    return _json.loads(_fopid._read_result_text(str(path)))
