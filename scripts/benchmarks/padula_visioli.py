#!/usr/bin/env python3
"""Padula and Visioli (2011) reproduced and beaten (issue 24, item 1), by fopid_tune alone.

    padula_visioli.py FOPID_TUNE PADULA_VISIOLI_CELLS OUT.json OUT.md [--budget N] [--side-budget M] [--jobs J]
                      [--robust-budget B] [--robust-samples S] [--robust-validate V]

For each of the 16 cells (K = T = 1, τ ∈ {0.1, 0.3, 0.5, 0.7}, set point / load, Ms target 1.4 /
2.0) it takes the rule's controller from the library (the program padula_visioli_cells), measures
its IAE (`simulate`) and its Ms on the exact frequency response (`analyze`), then tunes with
`tune --max-sensitivity` (the continuous loop's Ms, Nyquist-stable):

  tuned            the same series FOPID (N fixed at 10, the rule's filter), Ms <= the rule's Ms
  tuned_at_target  the same, Ms <= the target, where the rule's Ms is above its target
  fopid            the parallel FOPID Kp + Ki s^-a + Kd s^b/(Tf s + 1), Tf = (Td/N)^(1/ν) of the
                   rule (its derivative filter's corner), Ms <= the rule's Ms
  pid              the same parallel form with a = b = 1 (--fix a=1,b=1), Ms <= the rule's Ms

(`tuned` with --budget evaluations, the other three with --side-budget) and re-measures every tuned controller with `simulate` and `analyze`.
With --robust-budget B > 0 (default 1000) it adds the robust variant (`robust` per cell): the series
FOPID tuned under --uncertainty K=0.2,T=0.2,L=0.2 (--robust-samples training draws, risk cvar:0.9,
Ms <= the rule's Ms on the nominal loop), and the held-out CVaR90 of the rule, of `tuned` and of it
on the same --robust-validate held-out draws (draw seed 1); the robust search starts (--initial)
from whichever of the rule and `tuned` has the lower training risk. Given gains are scored by a tune that
holds all five (--fix) with --budget 1, so its one candidate, validated, is those gains. The horizon: 20 (T + L) at
the default step (T + L)/200 for τ >= 0.3; 10 (T + L) at (T + L)/400 for τ = 0.1, where the rule
loops are fast (Kp up to 7) and the default step resolves them less well (docs/benchmarks.md).
Every number written comes from a fopid_tune output file; nothing is computed here but ratios.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fopid_cli import gains_text, recorded_command, run  # noqa: E402

SEED = 1
N_FIXED = 10.0
ROBUST_UNCERTAINTY = "K=0.2,T=0.2,L=0.2"


def grid(tau):
    """(--horizon, --sample-time) flags of a cell; none: the plant's default grid."""
    if tau == 0.1:
        h = (1 + 1 / 9) / 400
        return ["--horizon", repr(4000 * h), "--sample-time", repr(h)]
    return []


def plant_name(tau):
    return "padula_visioli_tau0" + str(int(round(tau * 10)))


SERIES = ["Kp", "Ti", "Td", "nu", "N"]
PARALLEL = ["Kp", "Ki", "Kd", "a", "b"]


def measure(tool, cell, form, gains, workdir, tag, tf=None):
    """IAE (simulate) and the continuous loop's margins (analyze) of one controller."""
    names = SERIES if form == "fopid_series" else PARALLEL
    common = ["--plant", plant_name(cell["tau"]), "--controller", form, "--gains", gains_text(gains, names)]
    if tf is not None:
        common += ["--derivative-filter", repr(tf)]
    sim_dir = os.path.join(workdir, tag + "_sim")
    run(tool, ["simulate"] + common + ["--task", cell["task"]] + grid(cell["tau"]) + ["--out", sim_dir])
    analysis = os.path.join(workdir, tag + "_analysis.json")
    run(tool, ["analyze"] + common + grid(cell["tau"]) + ["--out", analysis])
    with open(os.path.join(sim_dir, "metrics.json")) as f:
        metrics = json.load(f)
    with open(analysis) as f:
        margins = json.load(f)["margins"]["continuous"]
    task = metrics["tasks"][0] if isinstance(metrics.get("tasks"), list) else metrics["tasks"][cell["task"]]
    return {
        "gains": dict(gains),
        "iae": metrics["total_cost"],
        "ms": margins["max_sensitivity"],
        "pm_deg": margins["phase_margin_deg"],
        "gm_db": margins["gain_margin_upper_db"],
        "crossover_rad_s": margins["crossover_rad_s"],
        "max_noise_sensitivity": margins["max_noise_sensitivity"],
        "stable": margins["stable"],
        "overshoot_pct": task["overshoot_percent"],  # set-point runs only (none on a load step)
        "peak_abs_error": task["peak_abs_error"],
        "settling_time_s": task["settling_time_s"],
        "sample_time_s": task["sample_time_s"],
        "horizon_s": task["horizon_s"],
    }


def tune(tool, cell, form, bounds, fix, ms_bound, budget, workdir, tag, tf=None):
    names = SERIES if form == "fopid_series" else PARALLEL
    out = os.path.join(workdir, tag + "_tune.json")
    args = ["tune", "--plant", plant_name(cell["tau"]), "--controller", form, "--task", cell["task"]] + grid(cell["tau"])
    args += ["--bounds", ",".join(f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in bounds.items())]
    if fix:
        args += ["--fix", ",".join(f"{k}={v!r}" for k, v in fix.items())]
    if tf is not None:
        args += ["--derivative-filter", repr(tf)]
    args += ["--max-sensitivity", repr(ms_bound), "--budget", str(budget), "--seed", str(SEED), "--threads", "1",
             "--quiet", "--out", out]
    run(tool, args)
    with open(out) as f:
        result = json.load(f)
    gains = {n: result["gains"][n] for n in names}
    measured = measure(tool, cell, form, gains, workdir, tag, tf)
    measured.update({"ms_bound": ms_bound, "budget": budget, "seed": SEED, "feasible": result["feasible"],
                     "bounds_hit": result["bounds_hit"], "command": recorded_command(result, workdir)})
    return measured


ROBUST_KEYS = ("mean", "p50", "p90", "cvar90", "worst", "diverged_fraction", "costs", "worst_draw")


def robust_args(cell, settings):
    """The held-out draws of a cell: the same uncertainty, draw seed and count for every controller."""
    return ["--uncertainty", settings["uncertainty"], "--samples", str(settings["samples"]), "--risk", settings["risk"],
            "--draw-seed", str(settings["draw_seed"]), "--validate", str(settings["validate"])]


def robust_tune(tool, cell, bounds, fix, ms_bound, settings, workdir, tag, initial=None):
    """The series FOPID tuned for the risk of its training draws, Ms <= ms_bound on the nominal loop."""
    out = os.path.join(workdir, tag + "_tune.json")
    args = ["tune", "--plant", plant_name(cell["tau"]), "--controller", "fopid_series", "--task", cell["task"]] + grid(cell["tau"])
    args += ["--bounds", ",".join(f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in bounds.items())]
    args += ["--fix", ",".join(f"{k}={v!r}" for k, v in fix.items())]
    args += ["--initial", gains_text(initial, SERIES)] if initial is not None else []
    args += ["--max-sensitivity", repr(ms_bound)] if ms_bound is not None else []
    args += robust_args(cell, settings)
    args += ["--budget", str(settings["budget"]), "--seed", str(SEED), "--threads", "1", "--quiet", "--out", out]
    run(tool, args)
    with open(out) as f:
        result = json.load(f)
    return result


def training_cost(result):
    """The risk of the optimum's training draw costs: what the search minimised."""
    return result["runs"][result["best_run"]]["best_cost"]


def held_out(tool, cell, bounds, gains, settings, workdir, tag):
    """Given gains on the held-out draws: tune with every gain held (--fix) and a budget of 1, whose one
    candidate is the gains themselves; its `robust.validation` is their held-out costs."""
    one = dict(settings, budget=1)
    result = robust_tune(tool, cell, bounds, gains, None, one, workdir, tag)
    if any(result["gains"][n] != gains[n] for n in SERIES):
        sys.exit(f"padula_visioli.py: {tag}: the held tune evaluated {result['gains']}, not {gains}")
    v = result["robust"]["validation"]
    return {"gains": dict(gains), "training_cost": training_cost(result), "validation": {k: v[k] for k in ROBUST_KEYS},
            "command": recorded_command(result, workdir)}


def do_robust(tool, cell, entry, series_box, settings, workdir, tag):
    """The rule and the nominal optimum on the held-out draws, then the robust tune, started from
    whichever of the two has the lower training risk (the training draws only: the held-out ones
    judge, they do not choose)."""
    out = {"settings": dict(settings, seed=SEED, ms_bound="the rule's Ms, nominal loop"),
           "rule": held_out(tool, cell, series_box, entry["rule"]["gains"], settings, workdir, tag + "_rule_held"),
           "nominal": held_out(tool, cell, series_box, entry["tuned"]["gains"], settings, workdir, tag + "_nominal_held")}
    start = min(("rule", "nominal"), key=lambda k: out[k]["training_cost"])
    result = robust_tune(tool, cell, series_box, {"N": N_FIXED}, entry["rule"]["ms"], settings, workdir, tag + "_robust",
                         initial=out[start]["gains"])
    gains = {n: result["gains"][n] for n in SERIES}
    tuned = measure(tool, cell, "fopid_series", gains, workdir, tag + "_robust")
    v = result["robust"]["validation"]
    tuned.update({"initial": start, "validation": {k: v[k] for k in ROBUST_KEYS},
                  "training_costs": result["robust"]["training_costs"], "training_cost": training_cost(result),
                  "feasible": result["feasible"], "bounds_hit": result["bounds_hit"], "ms_bound": entry["rule"]["ms"],
                  "command": recorded_command(result, workdir)})
    out["robust"] = tuned
    cvar = {k: out[k]["validation"]["cvar90"] for k in ("rule", "nominal", "robust")}
    out["robust_vs_rule_pct"] = 100 * (cvar["robust"] - cvar["rule"]) / cvar["rule"]
    out["robust_vs_nominal_pct"] = 100 * (cvar["robust"] - cvar["nominal"]) / cvar["nominal"]
    out["nominal_vs_rule_pct"] = 100 * (cvar["nominal"] - cvar["rule"]) / cvar["rule"]
    return out


def do_cell(tool, cell, budget, side_budget, robust, workdir):
    tag = f"{cell['task']}_{cell['ms_target']}_{cell['tau']}"
    rule_gains = cell["gains"]
    rule = measure(tool, cell, "fopid_series", rule_gains, workdir, tag + "_rule")
    rule["meets_target"] = rule["ms"] <= cell["ms_target"]
    kp = rule_gains["Kp"]
    series_box = {"Kp": (0.2 * kp, 3.0 * kp), "Ti": (0.05, 5.0), "Td": (0.0, 3.0), "nu": (0.6, 1.9), "N": (1.0, 100.0)}
    entry = dict(cell)
    del entry["gains"]
    entry["horizon_s"] = rule["horizon_s"]
    entry["sample_time_s"] = rule["sample_time_s"]
    entry["rule"] = rule
    entry["tuned"] = tune(tool, cell, "fopid_series", series_box, {"N": N_FIXED}, rule["ms"], budget, workdir, tag + "_tuned")
    if not rule["meets_target"]:
        entry["tuned_at_target"] = tune(tool, cell, "fopid_series", series_box, {"N": N_FIXED}, cell["ms_target"], side_budget,
                                        workdir, tag + "_target")
    tf = (rule_gains["Td"] / rule_gains["N"]) ** (1 / rule_gains["nu"])
    parallel_box = {"Kp": (0.0, 3.0 * kp), "Ki": (0.0, 6.0 * kp / rule_gains["Ti"]), "Kd": (0.0, 3.0 * kp * rule_gains["Td"] + 1.0),
                    "a": (0.5, 1.5), "b": (0.5, 1.5)}
    entry["derivative_filter_s"] = tf
    entry["fopid"] = tune(tool, cell, "fopid", parallel_box, {}, rule["ms"], side_budget, workdir, tag + "_fopid", tf)
    entry["pid"] = tune(tool, cell, "fopid", parallel_box, {"a": 1.0, "b": 1.0}, rule["ms"], side_budget, workdir, tag + "_pid", tf)
    entry["tuned_vs_rule_pct"] = 100 * (entry["tuned"]["iae"] - rule["iae"]) / rule["iae"]
    entry["fopid_vs_pid_pct"] = 100 * (entry["fopid"]["iae"] - entry["pid"]["iae"]) / entry["pid"]["iae"]
    if robust:
        entry["robust"] = do_robust(tool, cell, entry, series_box, robust, workdir, tag)
    return entry


def markdown(cells, budget, side_budget):
    lines = [
        "# Padula and Visioli (2011): the rules, and fopid_tune on their own terms",
        "",
        f"Made by `scripts/reproduce-benchmarks.sh` (budget {budget} evaluations for `tuned`, {side_budget} for the others; seed {SEED}). IAE of a unit",
        "step over the cell's horizon; Ms of the continuous loop (exact frequency response, `analyze`). `tuned`:",
        "the rule's series FOPID structure (N = 10) tuned for least IAE under Ms <= the rule's own Ms; `at target`:",
        "under Ms <= the target, where the rule misses it; `FOPID`/`PID`: the parallel form with the rule's",
        "derivative filter corner, fractional and a = b = 1, under Ms <= the rule's Ms.",
        "",
        "| task | Ms target | τ | horizon s | rule IAE | rule Ms | tuned IAE | tuned Ms | Δ vs rule | at target IAE (Ms) | FOPID IAE (Ms) | PID IAE (Ms) | FOPID vs PID |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in cells:
        t = c.get("tuned_at_target")
        at = f"{t['iae']:.5f} ({t['ms']:.4f})" if t else "rule meets it"
        lines.append(
            f"| {c['task']} | {c['ms_target']} | {c['tau']} | {c['horizon_s']:.4g} | {c['rule']['iae']:.5f} | {c['rule']['ms']:.4f} | "
            f"{c['tuned']['iae']:.5f} | {c['tuned']['ms']:.4f} | {c['tuned_vs_rule_pct']:+.2f} % | {at} | "
            f"{c['fopid']['iae']:.5f} ({c['fopid']['ms']:.4f}) | {c['pid']['iae']:.5f} ({c['pid']['ms']:.4f}) | {c['fopid_vs_pid_pct']:+.2f} % |")
    robust = [c for c in cells if "robust" in c]
    if robust:
        st = robust[0]["robust"]["settings"]
        lines += [
            "",
            f"## Robust variant: ±20 % on K, T and L (`--uncertainty {st['uncertainty']}`)",
            "",
            f"`robust`: the series FOPID (N = 10) tuned for the {st['risk']} risk of {st['samples']} training draws, budget {st['budget']},",
            "Ms <= the rule's Ms on the nominal loop. Each controller's CVaR90 (mean of the worst 10 %) of the IAE over",
            f"the same {st['validate']} held-out draws (draw seed {st['draw_seed']}, stream 2): the rule's, the nominal optimum's (`tuned`)",
            "and the robust one's, the first two by a tune with every gain held (`--fix`, `--budget 1`). The robust search",
            "starts from whichever of the rule and `tuned` has the lower training risk (`start`).",
            "",
            "| task | Ms target | τ | rule CVaR90 | nominal CVaR90 | robust CVaR90 | robust vs rule | robust vs nominal | start | robust nominal IAE (Ms) |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for c in robust:
            r = c["robust"]
            lines.append(
                f"| {c['task']} | {c['ms_target']} | {c['tau']} | {r['rule']['validation']['cvar90']:.5f} | "
                f"{r['nominal']['validation']['cvar90']:.5f} | {r['robust']['validation']['cvar90']:.5f} | "
                f"{r['robust_vs_rule_pct']:+.2f} % | {r['robust_vs_nominal_pct']:+.2f} % | {r['robust']['initial']} | "
                f"{r['robust']['iae']:.5f} ({r['robust']['ms']:.4f}) |")
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tool")
    p.add_argument("cells_program")
    p.add_argument("out_json")
    p.add_argument("out_md")
    p.add_argument("--budget", type=int, default=4000)
    p.add_argument("--side-budget", type=int, default=2000)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--robust-budget", type=int, default=1000, help="evaluations of each robust tune (0: no robust variant)")
    p.add_argument("--robust-samples", type=int, default=32)
    p.add_argument("--robust-validate", type=int, default=500)
    p.add_argument("--only", default=None, help="task_ms_tau of one cell, e.g. load_2.0_0.7 (for trials)")
    a = p.parse_args()
    cells = json.loads(subprocess.run([a.cells_program], check=True, capture_output=True, text=True).stdout)["cells"]
    if a.only:
        cells = [c for c in cells if f"{c['task']}_{c['ms_target']}_{c['tau']}" == a.only]
    robust = None
    if a.robust_budget > 0:
        robust = {"uncertainty": ROBUST_UNCERTAINTY, "samples": a.robust_samples, "risk": "cvar:0.9", "draw_seed": SEED,
                  "validate": a.robust_validate, "budget": a.robust_budget}
    with tempfile.TemporaryDirectory() as workdir:
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            entries = list(pool.map(lambda c: do_cell(a.tool, c, a.budget, a.side_budget, robust, workdir), cells))
    result = {"schema": "fopid-tune/benchmark-padula-visioli/1",
              "source": "Padula, Visioli (2011) J. Process Control 21:69-81; rules as transcribed in "
                        "github.com/mariuszmatusiak/pvfopid pv_controller.m (not checked against the paper's text)",
              "budget": a.budget, "side_budget": a.side_budget, "seed": SEED, "robust": robust, "cells": entries}
    for path, text in ((a.out_json, json.dumps(result, indent=1) + "\n"), (a.out_md, markdown(entries, a.budget, a.side_budget))):
        tmp = path + ".part"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)


if __name__ == "__main__":
    main()
