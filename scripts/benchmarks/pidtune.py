#!/usr/bin/env python3
"""MATLAB pidtune's designs on 1/(s + 1)^3 (issue 24, item 3), by fopid_tune alone.

    pidtune.py FOPID_TUNE OUT.json OUT.md [--budget N]

Published (MathWorks' pidtune page): the PI Kp 1.14, Ki 0.454 (60° phase margin, crossover
0.52 rad/s) and the PIDF Kp 2.72, Ki 0.985, Kd 1.72, Tf 0.00875 s (crossover 1 rad/s). Ours:
  at_specs     tune --crossover/--phase-margin with the same structure (PI: Kd = 0, a = 1; PIDF:
               a = b = 1 and the same Tf), the published crossover and 60°;
  least_iae    tune for the least set-point IAE under Ms <= the published design's own Ms (as
               analyze measures it), integer (the same structure) and fractional (a, b free;
               the PI's fractional twin keeps Kd = 0).
Every figure from `analyze` (continuous loop) and `simulate` (set point and load, 60 s, the
default step 0.015 s).
"""
import argparse
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fopid_cli import gains_text, recorded_command, run  # noqa: E402

PLANT = "third_order_lag"
NAMES = ("Kp", "Ki", "Kd", "a", "b")
PUBLISHED = [
    {"name": "PI", "gains": {"Kp": 1.14, "Ki": 0.454, "Kd": 0.0, "a": 1.0, "b": 1.0}, "tf": None, "crossover_rad_s": 0.52,
     "integer_fix": "Kd=0,a=1,b=1", "fractional_fix": "Kd=0,b=1", "bounds": "Kp=0:5,Ki=0:5,Kd=0:5,a=0.5:1.5,b=0.5:1.5"},
    {"name": "PIDF", "gains": {"Kp": 2.72, "Ki": 0.985, "Kd": 1.72, "a": 1.0, "b": 1.0}, "tf": 0.00875, "crossover_rad_s": 1.0,
     "integer_fix": "a=1,b=1", "fractional_fix": None, "bounds": "Kp=0:10,Ki=0:5,Kd=0:5,a=0.5:1.5,b=0.5:1.5"},
]


def filt(tf):
    return [] if tf is None else ["--derivative-filter", repr(tf)]


def measure(tool, gains, tf, workdir, tag):
    analysis = os.path.join(workdir, tag + ".json")
    run(tool, ["analyze", "--plant", PLANT, "--gains", gains_text(gains, NAMES)] + filt(tf) + ["--out", analysis])
    with open(analysis) as f:
        m = json.load(f)["margins"]["continuous"]
    sim = os.path.join(workdir, tag + "_sim")
    run(tool, ["simulate", "--plant", PLANT, "--task", "both", "--gains", gains_text(gains, NAMES)] + filt(tf) + ["--out", sim])
    with open(os.path.join(sim, "metrics.json")) as f:
        tasks = json.load(f)["tasks"]
    return {"gains": dict(gains), "derivative_filter_s": tf, "crossover_rad_s": m["crossover_rad_s"],
            "phase_margin_deg": m["phase_margin_deg"], "gain_margin_upper_db": m["gain_margin_upper_db"],
            "ms": m["max_sensitivity"], "max_noise_sensitivity": m["max_noise_sensitivity"], "stable": m["stable"],
            "iae_setpoint": tasks["setpoint"]["iae"], "iae_load": tasks["load"]["iae"],
            "overshoot_pct": tasks["setpoint"]["overshoot_percent"]}


def tune(tool, args, tf, workdir, tag):
    out = os.path.join(workdir, tag + "_tune.json")
    run(tool, ["tune", "--plant", PLANT] + args + filt(tf) + ["--seed", "1", "--threads", "1", "--quiet", "--out", out])
    with open(out) as f:
        result = json.load(f)
    row = measure(tool, {n: result["gains"][n] for n in NAMES}, tf, workdir, tag)
    row["command"] = recorded_command(result, workdir)
    return row


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tool")
    p.add_argument("out_json")
    p.add_argument("out_md")
    p.add_argument("--budget", type=int, default=2000)
    a = p.parse_args()
    designs = []
    with tempfile.TemporaryDirectory() as w:
        for d in PUBLISHED:
            tag = d["name"]
            published = measure(a.tool, d["gains"], d["tf"], w, tag + "_published")
            entry = {"name": d["name"], "plant": PLANT, "published": published,
                     "source": "MathWorks pidtune documentation (1/(s+1)^3 example)"}
            entry["at_specs"] = tune(a.tool, ["--fix", d["integer_fix"], "--bounds", d["bounds"], "--crossover",
                                              repr(d["crossover_rad_s"]), "--phase-margin", "60", "--budget", "20000"],
                                     d["tf"], w, tag + "_specs")
            ms = published["ms"]
            common = ["--bounds", d["bounds"], "--task", "setpoint", "--max-sensitivity", repr(ms), "--budget", str(a.budget)]
            entry["least_iae_integer"] = tune(a.tool, common + ["--fix", d["integer_fix"]], d["tf"], w, tag + "_int")
            entry["least_iae_fractional"] = tune(a.tool, common + (["--fix", d["fractional_fix"]] if d["fractional_fix"] else []),
                                                 d["tf"], w, tag + "_frac")
            designs.append(entry)
    result = {"schema": "fopid-tune/benchmark-pidtune/1", "budget": a.budget, "designs": designs}
    lines = ["# MATLAB pidtune on 1/(s + 1)^3: published, at the same specifications, least IAE at the same Ms", "",
             f"Made by `scripts/reproduce-benchmarks.sh` (least-IAE budget {a.budget}, seed 1). `analyze` and `simulate` "
             "(60 s, step 0.015 s).", "",
             "| design | row | Kp | Ki | Kd | a | b | ωc rad/s | PM ° | Ms | max abs CS | IAE set point | IAE load | overshoot % |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in designs:
        for label in ("published", "at_specs", "least_iae_integer", "least_iae_fractional"):
            r = e[label]
            g = r["gains"]
            lines.append(f"| {e['name']} | {label} | {g['Kp']:.5g} | {g['Ki']:.5g} | {g['Kd']:.5g} | {g['a']:.4g} | {g['b']:.4g} | "
                         f"{r['crossover_rad_s']:.4g} | {r['phase_margin_deg']:.2f} | {r['ms']:.4f} | {r['max_noise_sensitivity']:.4g} | "
                         f"{r['iae_setpoint']:.5f} | {r['iae_load']:.5f} | {r['overshoot_pct']:.2f} |")
    for path, text in ((a.out_json, json.dumps(result, indent=1) + "\n"), (a.out_md, "\n".join(lines) + "\n")):
        with open(path + ".part", "w") as f:
            f.write(text)
        os.replace(path + ".part", path)


if __name__ == "__main__":
    main()
