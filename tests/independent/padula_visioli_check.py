#!/usr/bin/env python3
"""Checks the committed Padula–Visioli benchmark (results/benchmarks/padula_visioli.json, made by
scripts/reproduce-benchmarks.sh) with implementations of its own:

  - the rule's gains, from this file's own copy of the rule tables (issue 24's transcription),
    to 1e-12 relative;
  - every controller's Ms, from the exact frequency response written here
    (C(jω) e^{−jωL}/(jω + 1) on a log grid, 1e-4 to 1e4 rad/s, the peak refined by golden
    section), within 0.5 % of the file's (analyze's);
  - the rule's IAE in all 16 cells, and the tuned series FOPID's, by plant_model.py's
    Grünwald–Letnikov loop Richardson-extrapolated (its own method), within 0.5 %;
  - the bar: tuned IAE <= rule IAE in every cell (the file's and this file's), tuned Ms <= rule Ms (1 + 1e-4) by this file's
    Ms; where the rule misses its Ms target, tuned_at_target's Ms <= target (1 + 1e-4).
  - the robust variant (`robust`, where present): the robust optimum's Ms <= the rule's (1 + 1e-4) by
    this file's Ms; the three held-out sets (rule, nominal, robust) have the settings' number of
    draws, and their mean, worst and CVaR90 (the mean of the worst ceil(0.1 V)) recomputed from the
    recorded costs; each worst draw's factors rebuilt from (draw seed, stream 2, index) by
    plant_draw.py bit for bit (so the three are scored on the same draws), its plant the nominal one
    times them; and in the ROBUST_COST_CELLS the worst draw's IAE recomputed by plant_model.py's
    GL + Richardson on the drawn plant within 0.5 %.

    padula_visioli_check.py [RESULT.json]     exit 1 on the first failure, naming the cell
"""
import cmath
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plant_draw  # noqa: E402
import plant_model  # noqa: E402

TABLES = {  # (task, Ms): ((a, b, c) Kp in τ, Ti in L/T, Td in L/T)
    ("setpoint", 1.4): ((0.6503, -0.9166, -0.6741), (0.04701, -0.2611, 0.9276), (0.3563, 1.2, 0.0003108)),
    ("setpoint", 2.0): ((0.9294, -0.9330, -0.9205), (-0.001427, -1.0030, 1.0310), (0.4203, 1.2290, 0.01822)),
    ("load", 1.4): ((0.2776, -1.0950, -0.1426), (0.6241, 0.5573, 0.0442), (0.4793, 0.7469, -0.02393)),
    ("load", 2.0): ((0.1804, -1.4490, 0.2319), (0.6426, 0.8069, 0.05627), (0.5970, 0.5568, -0.09536)),
}
IAE_TOLERANCE = 5e-3
MS_TOLERANCE = 5e-3
MS_BOUND_SLACK = 1e-4
# The cells whose held-out worst draws are re-simulated here (each a GL + Richardson run of a few seconds).
ROBUST_COST_CELLS = {("setpoint", 1.4, 0.3), ("load", 1.4, 0.7)}


def rule_gains(task, ms, tau):
    kp, ti, td = TABLES[(task, ms)]
    x = tau / (1 - tau)  # L/T with T = 1
    if task == "setpoint" and ms == 1.4:
        nu = 1.1 if tau < 0.1 else 1.2
    else:
        nu = 1.0 if tau < 0.1 else (1.1 if tau < 0.4 else 1.2)
    f = lambda k, v: k[0] * v ** k[1] + k[2]  # noqa: E731
    return {"Kp": f(kp, tau), "Ti": f(ti, x), "Td": f(td, x), "nu": nu, "N": 10.0}


def controller(row, tf):
    g = row["gains"]
    if "Ti" in g:
        kp, ti, td, nu, n = (g[k] for k in ("Kp", "Ti", "Td", "nu", "N"))
        return lambda s: kp * (ti * s + 1) / (ti * s) * (td * s ** nu + 1) / (td / n * s ** nu + 1)
    kp, ki, kd, a, b = (g[k] for k in ("Kp", "Ki", "Kd", "a", "b"))
    return lambda s: kp + ki * s ** (-a) + kd * s ** b / (tf * s + 1)


def max_sensitivity(row, L, tf):
    c = controller(row, tf)
    sens = lambda w: abs(1 / (1 + c(1j * w) * cmath.exp(-1j * w * L) / (1j * w + 1)))  # noqa: E731
    n = 20000
    ws = [10 ** (-4 + 8 * i / n) for i in range(n + 1)]
    values = [sens(w) for w in ws]
    best = 0.0
    for i in sorted(range(1, n), key=lambda i: -values[i])[:5]:
        lo, hi = math.log(ws[i - 1]), math.log(ws[i + 1])
        for _ in range(80):  # golden section on ln ω
            m1, m2 = hi - 0.618 * (hi - lo), lo + 0.618 * (hi - lo)
            if sens(math.exp(m1)) < sens(math.exp(m2)):
                lo = m1
            else:
                hi = m2
        best = max(best, sens(math.exp(0.5 * (lo + hi))), values[i])
    return best


def iae(cell, row, tf):
    g = row["gains"]
    form = "fopid_series" if "Ti" in g else "fopid"
    names = ("Kp", "Ti", "Td", "nu", "N") if form == "fopid_series" else ("Kp", "Ki", "Kd", "a", "b")
    case = {"plant": {"numerator": [[1.0, 0]], "denominator": [[1.0, 1], [1.0, 0]], "delay_s": cell["plant"]["L"]},
            "form": form, "gains": [g[k] for k in names], "task": cell["task"]}
    if form == "fopid":
        case["derivative_filter_s"] = tf
    h = cell["sample_time_s"]
    steps = int(round(cell["horizon_s"] / h))
    return plant_model.gl_richardson(case, h, steps)["iae"]


def fopdt(L):
    return {"numerator": [[1.0, 0]], "denominator": [[1.0, 1], [1.0, 0]], "delay_s": L}


def check_robust(cell, name, ms_rule, tf, check):
    robust = cell["robust"]
    settings = robust["settings"]
    spreads = [(item.split("=")[0], float(item.split("=")[1])) for item in settings["uncertainty"].split(",")]
    ms = max_sensitivity(robust["robust"], cell["plant"]["L"], tf)
    check(abs(ms - robust["robust"]["ms"]) <= MS_TOLERANCE * ms, f"{name}: robust Ms {robust['robust']['ms']:.6f} vs {ms:.6f} here")
    check(ms <= ms_rule * (1 + MS_BOUND_SLACK), f"{name}: robust Ms {ms:.6f} <= rule's {ms_rule:.6f}")
    for key in ("rule", "nominal", "robust"):
        v = robust[key]["validation"]
        costs = v["costs"]
        check(len(costs) == settings["validate"], f"{name}: {key} held-out draws {len(costs)} = {settings['validate']}")
        worst_n = math.ceil(0.1 * len(costs) - 1e-9)
        cvar = sum(sorted(costs)[-worst_n:]) / worst_n
        check(abs(v["cvar90"] - cvar) <= 1e-12 * cvar, f"{name}: {key} held-out CVaR90 {v['cvar90']:.6f} = mean of the worst {worst_n}")
        check(abs(v["mean"] - sum(costs) / len(costs)) <= 1e-12 * v["mean"] and v["worst"] == max(costs),
              f"{name}: {key} held-out mean and worst from the costs")
        w = v["worst_draw"]
        factors, drawn = plant_draw.draw(fopdt(cell["plant"]["L"]), settings["draw_seed"], 2, w["index"], spreads)
        check(factors == w["factors"] and costs[w["index"]] == w["cost"] == v["worst"],
              f"{name}: {key} worst draw {w['index']}'s factors {factors} rebuilt bit for bit")
        check(all(abs(a[0] - b[0]) <= 1e-15 * abs(a[0]) and a[1] == b[1] for a, b in
                  zip(drawn["numerator"] + drawn["denominator"], w["plant"]["numerator"] + w["plant"]["denominator"]))
              and abs(drawn["delay_s"] - w["plant"]["delay_s"]) <= 1e-15 * drawn["delay_s"],
              f"{name}: {key} worst draw's plant = the nominal one times its factors")
        if "--sample-time" not in robust[key]["command"]:  # the default grid: the nominal horizon, its step reduced to L/m
            h, steps = plant_model.default_grid(drawn, cell["horizon_s"])
            check(abs(h - w["sample_time_s"]) <= 1e-12 * h and steps == w["steps"],
                  f"{name}: {key} worst draw's grid h {w['sample_time_s']:.6g}, {w['steps']} steps by the default rule")
        if (cell["task"], cell["ms_target"], cell["tau"]) in ROBUST_COST_CELLS:
            g = robust[key]["gains"]
            case = {"plant": drawn, "form": "fopid_series", "gains": [g[k] for k in ("Kp", "Ti", "Td", "nu", "N")],
                    "task": cell["task"]}
            here = plant_model.gl_richardson(case, w["sample_time_s"], w["steps"])["iae"]
            check(abs(w["cost"] - here) <= IAE_TOLERANCE * here,
                  f"{name}: {key} worst held-out IAE {w['cost']:.6f} vs {here:.6f} by GL + Richardson on the drawn plant")


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "results", "benchmarks",
                                                                "padula_visioli.json")
    with open(path) as f:
        cells = json.load(f)["cells"]
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    check(len(cells) == 16 and {(c["task"], c["ms_target"], c["tau"]) for c in cells} ==
          {(t, m, x) for t in ("setpoint", "load") for m in (1.4, 2.0) for x in (0.1, 0.3, 0.5, 0.7)}, "16 cells")
    for cell in cells:
        name = f"{cell['task']} Ms {cell['ms_target']} tau {cell['tau']}"
        L = cell["plant"]["L"]
        tf = cell.get("derivative_filter_s")
        want = rule_gains(cell["task"], cell["ms_target"], cell["tau"])
        got = cell["rule"]["gains"]
        check(all(abs(got[k] - want[k]) <= 1e-12 * abs(want[k]) for k in want), f"{name}: rule gains")
        ms = {}
        for key in ("rule", "tuned", "tuned_at_target", "fopid", "pid"):
            if key not in cell:
                continue
            ms[key] = max_sensitivity(cell[key], L, tf)
            check(abs(ms[key] - cell[key]["ms"]) <= MS_TOLERANCE * ms[key],
                  f"{name}: {key} Ms {cell[key]['ms']:.6f} vs {ms[key]:.6f} here")
        reference = {}
        for key in ("rule", "tuned"):
            reference[key] = iae(cell, cell[key], tf)
            check(abs(cell[key]["iae"] - reference[key]) <= IAE_TOLERANCE * reference[key],
                  f"{name}: {key} IAE {cell[key]['iae']:.6f} vs {reference[key]:.6f} by GL + Richardson")
        check(reference["tuned"] <= reference["rule"], f"{name}: tuned IAE <= rule's by GL + Richardson too")
        check(cell["tuned"]["iae"] <= cell["rule"]["iae"],
              f"{name}: tuned IAE {cell['tuned']['iae']:.6f} <= rule's {cell['rule']['iae']:.6f}")
        check(ms["tuned"] <= ms["rule"] * (1 + MS_BOUND_SLACK), f"{name}: tuned Ms {ms['tuned']:.6f} <= rule's {ms['rule']:.6f}")
        for key in ("fopid", "pid"):
            check(ms[key] <= ms["rule"] * (1 + MS_BOUND_SLACK), f"{name}: {key} Ms {ms[key]:.6f} <= rule's {ms['rule']:.6f}")
        misses = ms["rule"] > cell["ms_target"]
        check(misses == ("tuned_at_target" in cell), f"{name}: tuned_at_target present iff the rule misses its target")
        if misses and "tuned_at_target" in cell:
            check(ms["tuned_at_target"] <= cell["ms_target"] * (1 + MS_BOUND_SLACK),
                  f"{name}: tuned_at_target Ms {ms['tuned_at_target']:.6f} <= {cell['ms_target']}")
        if "robust" in cell:
            check_robust(cell, name, ms["rule"], tf, check)
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
