#!/usr/bin/env python3
"""The loop margins of docs/model.md §10, written from that page alone (not from the C++ code): the
idealised channel's open loop L = C G, continuous (C(s) / s²) and discrete (GL operators behind a
zero-order hold), its gain crossover ωc (the highest frequency where |L| falls through 1), the
phase margin PM = 180° + ∠L(jωc) wrapped to (−180°, 180°], the largest sensitivity Ms = max |1/(1 + L)|
and the upper gain margin (from the phase crossover above ωc). Standard library only.

    loop_margins.py [FOPID_TUNE]

prints the margins of the reference gain sets; with FOPID_TUNE it also runs `fopid_tune analyze`
on each and exits 1 if a crossover, PM, Ms or upper gain margin differs from this implementation's by
more than 1e-6 relative (1e-6° for PM). tests/support/reference_values.hpp holds its four digits.
"""
import cmath
import json
import math
import os
import subprocess
import sys
import tempfile

T0 = 0.1
GAIN_SETS = {
    "paper": (5.7632, 0.005596, 3.296, 0.893, 0.394),
    "optimum": (20, 5, 9.51, 0, 0.672),
    "offset point untuned": (4, 0.5, 4, 0.9, 0.8),
}


def continuous_loop(gains):
    kp, ki, kd, a, b = gains

    def loop(w):
        s = 1j * w
        return (kp + ki * s ** (-a) + kd * s ** b) / (s * s)
    return loop, 1e-4, 1e4


def discrete_loop(gains):
    kp, ki, kd, a, b = gains

    def loop(w):
        z = cmath.exp(1j * w * T0)
        difference = 1 - 1 / z  # (1 − z⁻¹), on the principal branch for 0 < ωT0 < π
        controller = kp + ki * T0 ** a * difference ** (-a) + kd * T0 ** (-b) * difference ** b
        return controller * T0 * T0 * (z + 1) / (2 * (z - 1) ** 2)
    return loop, 1e-4, math.pi / T0 * (1 - 1e-9)


def grid(low, high, points):
    return [low * (high / low) ** (i / (points - 1)) for i in range(points)]


def bisect(f, low, high):
    """A root of f between low and high (a sign change), to the last bit."""
    f_low = f(low)
    for _ in range(200):
        mid = math.sqrt(low * high)
        if mid in (low, high):
            break
        if (f(mid) > 0) == (f_low > 0):
            low, f_low = mid, f(mid)
        else:
            high = mid
    return math.sqrt(low * high)


def wrap_deg(angle):
    a = math.remainder(angle, 360.0)
    return 180.0 if a == -180.0 else a


def margins(loop, low, high):
    ws = grid(low, high, 20001)
    magnitude = [abs(loop(w)) - 1 for w in ws]
    falls = [i for i in range(len(ws) - 1) if magnitude[i] > 0 >= magnitude[i + 1]]
    wc = bisect(lambda w: abs(loop(w)) - 1, ws[falls[-1]], ws[falls[-1] + 1])
    pm = wrap_deg(180.0 + math.degrees(cmath.phase(loop(wc))))
    # Ms: the largest |1/(1 + L)| on the grid, refined by golden-section search around it.
    sensitivity = [abs(1 / (1 + loop(w))) for w in ws]
    i = max(range(len(ws)), key=sensitivity.__getitem__)
    lo, hi = ws[max(i - 1, 0)], ws[min(i + 1, len(ws) - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    for _ in range(200):
        m1, m2 = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        if abs(1 / (1 + loop(m1))) > abs(1 / (1 + loop(m2))):
            hi = m2
        else:
            lo = m1
    ms = abs(1 / (1 + loop((lo + hi) / 2)))
    # The upper gain margin: at the first phase crossover above ωc (Im L = 0, Re L < 0).
    upper = None
    above = [w for w in ws if w > wc]
    for w1, w2 in zip(above, above[1:]):
        l1, l2 = loop(w1), loop(w2)
        if (l1.imag > 0) != (l2.imag > 0) and (l1.real + l2.real) < 0:
            wp = bisect(lambda w: loop(w).imag, w1, w2)
            upper = -20 * math.log10(abs(loop(wp)))
            break
    return {"crossover_rad_s": wc, "phase_margin_deg": pm, "max_sensitivity": ms, "gain_margin_upper_db": upper}


def main():
    tool = sys.argv[1] if len(sys.argv) > 1 else None
    failed = False
    with tempfile.TemporaryDirectory() as folder:
        for name, gains in GAIN_SETS.items():
            recorded = None
            if tool:
                out = os.path.join(folder, "a.json")
                subprocess.run([tool, "analyze", "--gains", ",".join(map(repr, gains)), "--scenario", "line",
                                "--probe-horizon", "100", "--out", out], check=True, stdout=subprocess.DEVNULL)
                with open(out, encoding="utf-8") as f:
                    recorded = json.load(f)["margins"]
            for domain, make in (("continuous", continuous_loop), ("discrete", discrete_loop)):
                mine = margins(*make(gains))
                print(f"{name}, {domain}: " + ", ".join(f"{k} {v:.9g}" if v is not None else f"{k} none"
                                                        for k, v in mine.items()))
                if recorded is None:
                    continue
                for key, value in mine.items():
                    theirs = recorded[domain][key]
                    if value is None or theirs is None:
                        ok = value is None and theirs is None
                    else:
                        scale = 1.0 if key == "phase_margin_deg" else abs(value)
                        ok = abs(theirs - value) <= 1e-6 * scale
                    failed = failed or not ok
                    print(f"    fopid_tune {key} {theirs}{'' if ok else '  FAILED'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
