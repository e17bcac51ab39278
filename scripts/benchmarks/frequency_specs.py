#!/usr/bin/env python3
"""Frequency-domain specification designs reproduced (issue 24, item 2), by fopid_tune alone.

    frequency_specs.py FOPID_TUNE OUT.json OUT.md [--budget N]

Two designs, each: the published controller, ours from `tune --crossover --phase-margin
--flat-phase` with the published structure (the same fixed orders or the same missing term), and an
integer controller meeting the same crossover and phase margin (no flat phase). Every one is
measured by `analyze` (crossover, phase margin, phase slope, Ms, gain margin, stability) and by
`simulate` on the set point at the plant's gain times 0.8, 1 and 1.2 (overshoot: the iso-damping
the flat phase buys).

  fluid_tank  66.16 e^{-1.93 s}/(12.72 s^0.5 + 1), ωc 0.1 rad/s, φm 60°, flat; published FOPID
              Kp -0.002934, Ki 0.01030, Kd 0.05335, λ 0.9, μ 0.5; ours with a = 0.9, b = 0.5 fixed;
              integer: PI. 300 s at 1.93/20 s.
  dc_servo    1.0263/(s (0.71 s + 1)), ωc 2.51 rad/s, φm 83.9°, flat; published FOPD
              2.6992 (1 + 0.6192 s^0.9694) (Shang, Liu, Zhao, Chen, ICUAS 2016); ours with Ki = 0;
              integer: PD. 10 s at 2.5 ms.
"""
import argparse
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fopid_cli import gains_text, recorded_command, run  # noqa: E402

GAIN_FACTORS = (0.8, 1.0, 1.2)
NAMES = ("Kp", "Ki", "Kd", "a", "b")

DESIGNS = [
    {"name": "fluid_tank", "gain": 66.16, "rest": "*exp(-1.93*s)/(12.72*s^0.5+1)",
     "plant": {"numerator": [[66.16, 0]], "denominator": [[12.72, 0.5], [1, 0]], "delay_s": 1.93},
     "specs": {"crossover_rad_s": 0.1, "phase_margin_deg": 60.0, "flat_phase": True},
     "grid": ["--horizon", "300.0185", "--sample-time", "0.0965"],
     "published": {"gains": {"Kp": -0.002934, "Ki": 0.01030, "Kd": 0.05335, "a": 0.9, "b": 0.5},
                   "source": "Monje, Vinagre, Feliu, Chen (2008) design as quoted for FOTF's c9mfpid (source of the printed numbers not found)"},
     "ours": {"fix": "a=0.9,b=0.5", "bounds": "Kp=-0.05:0.05,Ki=0:0.1,Kd=0:0.5"},
     "integer": {"name": "PI", "fix": "Kd=0,a=1,b=1", "bounds": "Kp=-0.05:0.05,Ki=0:0.1"}},
    {"name": "dc_servo", "gain": 1.0263, "rest": "/(s*(0.71*s+1))",
     "plant": {"numerator": [[1.0263, 0]], "denominator": [[0.71, 2], [1, 1]], "delay_s": 0.0},
     "specs": {"crossover_rad_s": 2.51, "phase_margin_deg": 83.9, "flat_phase": True},
     "grid": ["--horizon", "10", "--sample-time", "0.0025"],
     "published": {"gains": {"Kp": 2.6992, "Ki": 0.0, "Kd": 2.6992 * 0.6192, "a": 1.0, "b": 0.9694},
                   "source": "Shang, Liu, Zhao, Chen (ICUAS 2016), FOPD 2.6992 (1 + 0.6192 s^0.9694)"},
     "ours": {"fix": "Ki=0,a=1", "bounds": "Kp=0:20,Kd=0:20,b=0.5:1.5"},
     "integer": {"name": "PD", "fix": "Ki=0,a=1,b=1", "bounds": "Kp=0:20,Kd=0:20"}},
]


def expression(design, factor):
    return f"{factor * design['gain']!r}{design['rest']}"


def measure(tool, design, gains, workdir, tag):
    analysis = os.path.join(workdir, tag + ".json")
    run(tool, ["analyze", "--plant", design["name"], "--gains", gains_text(gains, NAMES)] + design["grid"] + ["--out", analysis])
    with open(analysis) as f:
        m = json.load(f)["margins"]["continuous"]
    achieved = {
        "crossover_rad_s": m["crossover_rad_s"],
        "phase_margin_deg": m["phase_margin_deg"],
        "phase_slope_deg_per_decade": m["phase_slope_deg_per_decade"],
        "phase_slope_rad_per_ln_w": m["phase_slope_deg_per_decade"] * math.pi / 180 / math.log(10),
        "max_sensitivity": m["max_sensitivity"],
        "gain_margin_upper_db": m["gain_margin_upper_db"],
        "stable": m["stable"],
    }
    overshoot = {}
    for factor in GAIN_FACTORS:
        sim = os.path.join(workdir, f"{tag}_{factor}")
        run(tool, ["simulate", "--plant", expression(design, factor), "--task", "setpoint", "--gains", gains_text(gains, NAMES)]
            + design["grid"] + ["--out", sim])
        with open(os.path.join(sim, "metrics.json")) as f:
            metrics = json.load(f)
        task = metrics["tasks"][0] if isinstance(metrics["tasks"], list) else metrics["tasks"]["setpoint"]
        overshoot[repr(factor)] = task["overshoot_percent"]
    achieved["overshoot_pct_by_gain_factor"] = overshoot
    achieved["overshoot_spread_pct"] = max(overshoot.values()) - min(overshoot.values())
    return achieved


def tune(tool, design, fix, bounds, flat, budget, workdir, tag):
    out = os.path.join(workdir, tag + "_tune.json")
    s = design["specs"]
    args = ["tune", "--plant", design["name"]] + design["grid"] + ["--fix", fix, "--bounds", bounds,
            "--crossover", repr(s["crossover_rad_s"]), "--phase-margin", repr(s["phase_margin_deg"])]
    if flat:
        args.append("--flat-phase")
    args += ["--budget", str(budget), "--seed", "1", "--threads", "1", "--quiet", "--out", out]
    run(tool, args)
    with open(out) as f:
        result = json.load(f)
    return {n: result["gains"][n] for n in NAMES}, result["frequency_specs"], recorded_command(result, workdir)


def gm(value):
    """The upper gain margin; none (null): no phase crossover above ωc, an infinite margin."""
    return "∞" if value is None else f"{value:.3g}"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tool")
    p.add_argument("out_json")
    p.add_argument("out_md")
    p.add_argument("--budget", type=int, default=20000)
    a = p.parse_args()
    designs = []
    with tempfile.TemporaryDirectory() as workdir:
        for d in DESIGNS:
            entry = {"name": d["name"], "plant": d["plant"], "specs": d["specs"], "budget": a.budget}
            entry["published"] = {"gains": d["published"]["gains"], "source": d["published"]["source"],
                                  "achieved": measure(a.tool, d, d["published"]["gains"], workdir, d["name"] + "_published")}
            gains, specs, command = tune(a.tool, d, d["ours"]["fix"], d["ours"]["bounds"], True, a.budget, workdir, d["name"] + "_ours")
            entry["gains"] = gains
            entry["achieved"] = measure(a.tool, d, gains, workdir, d["name"] + "_ours")
            entry["residuals"] = specs["residuals"]
            entry["command"] = command
            igains, ispecs, icommand = tune(a.tool, d, d["integer"]["fix"], d["integer"]["bounds"], False, a.budget, workdir,
                                            d["name"] + "_integer")
            entry["integer"] = {"name": d["integer"]["name"], "gains": igains, "residuals": ispecs["residuals"],
                                "command": icommand, "achieved": measure(a.tool, d, igains, workdir, d["name"] + "_integer")}
            designs.append(entry)
    result = {"schema": "fopid-tune/benchmark-frequency-specs/1", "gain_factors": list(GAIN_FACTORS), "designs": designs}
    lines = ["# Frequency-domain specification designs: published, ours, and an integer controller at the same ωc and φm", "",
             f"Made by `scripts/reproduce-benchmarks.sh` (budget {a.budget} a design, seed 1). Every figure from `analyze` "
             "(continuous loop) and `simulate` (set point, plant gain × 0.8 / 1 / 1.2).", "",
             "| plant | design | Kp | Ki | Kd | a | b | ωc rad/s | PM ° | slope rad | Ms | GM dB | overshoot % (×0.8 / 1 / 1.2) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in designs:
        for label, row in (("published", e["published"]), ("ours", e), (e["integer"]["name"], e["integer"])):
            g, m = row["gains"], row["achieved"]
            o = m["overshoot_pct_by_gain_factor"]
            lines.append(f"| {e['name']} | {label} | {g['Kp']:.6g} | {g['Ki']:.6g} | {g['Kd']:.6g} | {g['a']:.4g} | {g['b']:.4g} | "
                         f"{m['crossover_rad_s']:.5g} | {m['phase_margin_deg']:.3f} | {m['phase_slope_rad_per_ln_w']:.2e} | "
                         f"{m['max_sensitivity']:.4g} | {gm(m['gain_margin_upper_db'])} | "
                         + " / ".join(f"{o[k]:.2f}" for k in sorted(o, key=float)) + " |")
    for path, text in ((a.out_json, json.dumps(result, indent=1) + "\n"), (a.out_md, "\n".join(lines) + "\n")):
        with open(path + ".part", "w") as f:
            f.write(text)
        os.replace(path + ".part", path)


if __name__ == "__main__":
    main()
