#!/usr/bin/env python3
"""A second implementation of the plant draws of docs/plants.md ("Robust tuning"), written from that
page and from support/counter_random.hpp's definitions (SplitMix64's output function, FNV-1a), to
check the library's drawn plants bit for bit:

    plant_draw.py PLANT.json SEED STREAM INDEX NAME=R[,NAME=R...]

PLANT.json is the plant as term lists ({"numerator", "denominator", "delay_s", ...}); STREAM is
1 (training) or 2 (validation). Prints, as JSON, the factors by name and the drawn plant.
"""
import json
import sys

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15
OUTPUT = 0xD1B54A32D192ED03


def mix64(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def key(seed):
    return mix64((seed + GOLDEN) & MASK)


def then(chain, word):
    return mix64(chain ^ mix64((word + GOLDEN) & MASK))


def uniform(chain):
    bits = mix64(chain ^ OUTPUT)
    return ((bits >> 12) + 0.5) * 2.0 ** -52


def text_word(text):
    h = 0xCBF29CE484222325
    for byte in text.encode():
        h ^= byte
        h = (h * 0x100000001B3) & MASK
    return mix64(h)


def lag_term(den):
    if len(den) != 2:
        raise ValueError("no lag term")
    return 0 if den[1][1] == 0 and den[0][1] > 0 else 1


def draw(plant, seed, stream, index, spreads):
    chain = then(then(key(seed), stream), index)
    out = json.loads(json.dumps(plant))
    factors = {}
    for name, r in spreads:
        u = uniform(then(chain, text_word(name)))
        low, high = 1.0 - r, 1.0 + r
        f = min(max(low + u * (high - low), low), high)
        factors[name] = f
        if name == "K":
            for t in out["numerator"]:
                t[0] *= f
        elif name == "L":
            out["delay_s"] *= f
        elif name == "T":
            out["denominator"][lag_term(out["denominator"])][0] *= f
        elif name == "alpha":
            out["denominator"][lag_term(out["denominator"])][1] *= f
        elif name[0] == "a":
            out["denominator"][int(name[1:])][0] *= f
        else:
            out["numerator"][int(name[1:])][0] *= f
    return factors, out


def main():
    with open(sys.argv[1]) as f:
        plant = json.load(f)
    spreads = [(item.split("=")[0], float(item.split("=")[1])) for item in sys.argv[5].split(",")]
    factors, drawn = draw(plant, int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), spreads)
    json.dump({"factors": factors, "plant": drawn}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
