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
    task="setpoint" | "load" | "both", controller="fopid" | "fopid_series", max_sensitivity=None,
    require_stable=False, min_phase_margin=None, uncertainty=None | "K=0.2,T=0.2,L=0.1", samples=16,
    risk="cvar:0.9", seed=1, draw_seed=None, ...)``, the cost of ``fopid_tune tune --plant`` with the
    same flags (a candidate that breaks a constraint costs more than every one that keeps them;
    with ``uncertainty`` the risk over `samples` training draws of `draw_seed`, default `seed`).

    ``evaluate(X)`` takes an (n, 5) float64 array (C or Fortran order, read in place), one row per
    candidate in the order of ``names``, and returns the (n,) costs; the batch runs on the library's
    threads with the GIL released, so Python threads may call it on one Problem at once (nothing a
    call changes is shared). The box ``bounds`` (``tune``'s) is not enforced: any gains the command's
    ``eval`` takes are evaluated.
    """

    def __init__(self, scenario=None, *, plant=None, task=None, horizon=None, sample_time=None,
                 criterion="iae", controller=None, fractional=None, lookahead=None,
                 derivative_filter=None, latency=None, error_cap=None, uncertainty=None, samples=16,
                 risk="cvar:0.9", seed=1, threads=0, bounds=None, max_sensitivity=None,
                 require_stable=False, min_phase_margin=None, draw_seed=None):
        arguments = _model(scenario, plant, task, horizon, sample_time, criterion, fractional, controller,
                           lookahead, derivative_filter, latency, error_cap, uncertainty)
        arguments.update(samples=samples, risk=risk, seed=seed, threads=threads, bounds=bounds,
                         max_sensitivity=max_sensitivity, require_stable=require_stable,
                         min_phase_margin=min_phase_margin, draw_seed=draw_seed)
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
    ``warnings`` (what the gains cannot do, as the command prints it), ``to_json()`` (the command's
    result file), ``table1()`` (its Table 1 and verdict text; a plant's: its metrics and loop
    tables). A plant's result also has ``feasible`` (the constraints met) and ``bounds_hit``."""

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
        self.feasible = raw.get("feasible")
        self.bounds_hit = list(raw.get("bounds_hit", []))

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


def tune(scenario=None, *, plant=None, task=None, horizon=None, sample_time=None, budget=4000, seed=1,
         optimizer="ea", callback=None, criterion="iae", controller=None, fractional=None, lookahead=None,
         derivative_filter=None, latency=None, error_cap=None, uncertainty=None, samples=16, risk="cvar:0.9",
         draw_seed=None, validate=1000, population=0, threads=0, bounds=None, fix=None, initial=None,
         max_sensitivity=None, require_stable=False, min_phase_margin=None):
    """Tune gains as ``fopid_tune tune`` does, with the same result for the same seed.

    Robot: ``scenario`` (default "all"), ``uncertainty`` an uncertainty set. Plant (``plant="1/(s+1)^3"``,
    ``task``, ``controller``, ``horizon``, ``sample_time``): ``fopid_tune tune --plant`` with its
    ``bounds``/``fix`` in the form's names, ``max_sensitivity``, ``require_stable``,
    ``min_phase_margin``, and ``uncertainty="K=0.2,T=0.2"`` with ``samples``, ``risk``, ``draw_seed``
    (default `seed`) and ``validate`` held-out draws; ``optimizer`` a name, "a,b" or a list (every one
    runs the whole budget; the best optimum is the result). ``Result.to_json()`` is the command's
    result file; ``Result.warnings`` what the gains cannot do (bounds hit, constraints broken,
    held-out draws diverged), ``Result.table1()`` the tables the command prints.

    ``callback(state)`` is called after every generation with a dict (optimizer, generation,
    evaluations, best_cost, median_cost, worst_cost, best_point); a true return stops the run.
    Ctrl-C (KeyboardInterrupt) stops it after the batch in progress; the robot's best found so far is
    returned with ``interrupted`` True (KeyboardInterrupt is raised only if nothing was evaluated);
    a plant's run raises KeyboardInterrupt, as the command writes nothing then.
    """
    arguments = _model(scenario, plant, task, horizon, sample_time, criterion, fractional, controller, lookahead,
                       derivative_filter, latency, error_cap, uncertainty)
    arguments.update(budget=budget, seed=seed, optimizer=optimizer, callback=callback, samples=samples,
                     risk=risk, draw_seed=draw_seed, validate=validate, population=population, threads=threads,
                     bounds=bounds, fix=fix, initial=initial, max_sensitivity=max_sensitivity,
                     require_stable=require_stable, min_phase_margin=min_phase_margin)
    where = f"plant={plant!r}" if plant is not None else f"scenario={_selector(scenario)!r}"
    arguments["command"] = f"fopid.tune({where}, budget={budget}, seed={seed}, optimizer={optimizer!r})"
    return Result(_fopid._tune(arguments))


def simulate(gains="paper", scenario=None, *, plant=None, task=None, horizon=None, sample_time=None,
             criterion="iae", controller=None, fractional=None, lookahead=None, derivative_filter=None,
             latency=None, error_cap=None, verdict_thresholds=None):
    """The closed loop of `gains` as ``fopid_tune simulate`` runs it, and what the command says of it.

    Returns ``{"runs": {id: {"t", "reference", "state", "error", "control", ...}}, "metrics": ...,
    "text": ..., "warnings": [...]}``: per scenario (robot; reference, state and error are (n, 3)
    arrays of x, y, theta, control (n, 2) the wheel torques) or task (plant; (n,) arrays of r, y, e,
    u and the load d); the dict the command writes to metrics.json; the text it prints; and what
    the gains cannot do. Robot: the metrics hold the deployability verdict (``metrics["deployability"]``,
    docs/deploying.md: the box of "paper" or of a result file given as `gains`, margins, torque,
    probes, steady error) and ``warnings`` names every failed check ("discrete Ms: ...");
    ``verdict_thresholds`` is the command's --verdict-thresholds text. Plant: ``warnings`` are the
    command's (a run that diverged or did not settle, an unstable loop). Robot gains: a dict, five
    numbers or the command's --gains text ("paper", a result file); a plant's: a dict of its
    form's names.
    """
    arguments = _model(scenario, plant, task, horizon, sample_time, criterion, fractional, controller,
                       lookahead, derivative_filter, latency, error_cap, None)
    arguments["scenario_selector"] = _selector(scenario)
    arguments["verdict_thresholds"] = verdict_thresholds
    raw = _fopid._simulate(gains, arguments)
    return {"runs": {k: dict(v) for k, v in raw["runs"].items()}, "metrics": _json.loads(raw["metrics_json"]),
            "text": raw["text"], "warnings": list(raw["warnings"])}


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
