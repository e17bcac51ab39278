#!/usr/bin/env python3
"""Checks the committed frequency-spec designs (results/benchmarks/frequency_specs.json, made by
scripts/reproduce-benchmarks.sh) on a frequency response written here from the plant's term lists
and the parallel FOPID Kp + Ki s^-a + Kd s^b: for "ours" (tune --crossover … --flat-phase),
|L(jωc)| = 1 within 0.5 % of ωc (the crossover found by bisection on |L| = 1), ∠L(jωc) + 180° within
0.2° of φm, |d∠L/d ln ω| <= 0.01 rad at ωc (central difference); the integer designs' crossover
and phase margin alike; and the file's analyze figures equal to these (crossover 0.1 %, PM 0.05°).

    frequency_specs_check.py [RESULT.json]     exit 1 on a failure
"""
import cmath
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def loop(design, gains):
    p = design["plant"]
    g = gains

    def L(w):
        s = 1j * w
        num = sum(c * s ** e for c, e in p["numerator"])
        den = sum(c * s ** e for c, e in p["denominator"])
        c = g["Kp"] + g["Ki"] * s ** (-g["a"]) + g["Kd"] * s ** g["b"]
        return c * num / den * cmath.exp(-s * p["delay_s"])
    return L


def crossover(L, guess):
    lo, hi = guess / 10, guess * 10
    f = lambda w: math.log(abs(L(w)))  # noqa: E731
    assert f(lo) > 0 > f(hi), "no crossover within a decade of the specified one"
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if f(mid) > 0 else (lo, mid)
    return math.sqrt(lo * hi)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "results", "benchmarks", "frequency_specs.json")
    with open(path) as f:
        designs = json.load(f)["designs"]
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    check({d["name"] for d in designs} == {"fluid_tank", "dc_servo"}, "two designs")
    for d in designs:
        spec = d["specs"]
        for label, row, flat in (("ours", d, True), (d["integer"]["name"], d["integer"], False)):
            L = loop(d, row["gains"])
            wc = crossover(L, spec["crossover_rad_s"])
            pm = 180 + math.degrees(cmath.phase(L(wc)))
            h = 1e-5
            slope = (cmath.phase(L(wc * math.exp(h)) / L(wc * math.exp(-h)))) / (2 * h)
            name = f"{d['name']} {label}"
            check(abs(wc - spec["crossover_rad_s"]) <= 5e-3 * spec["crossover_rad_s"], f"{name}: crossover {wc:.6g} rad/s")
            check(abs(pm - spec["phase_margin_deg"]) <= 0.2, f"{name}: phase margin {pm:.4f} deg")
            if flat:
                check(abs(slope) <= 0.01, f"{name}: phase slope {slope:.2e} rad per unit ln w")
            a = row["achieved"]
            check(abs(a["crossover_rad_s"] - wc) <= 1e-3 * wc, f"{name}: analyze's crossover {a['crossover_rad_s']:.6g}")
            check(abs(a["phase_margin_deg"] - pm) <= 0.05, f"{name}: analyze's phase margin {a['phase_margin_deg']:.4f}")
            if flat:
                check(abs(a["phase_slope_rad_per_ln_w"] - slope) <= 1e-3, f"{name}: analyze's slope {a['phase_slope_rad_per_ln_w']:.2e}")
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
