#!/usr/bin/env python3
"""CTest independent_simulated_costs: fopid_tune's closed loops against the independent model
(fopid_model.py, docs/model.md written out a second time) for every control law, every fractional
operator, a drawn plant and the model flags, on the paper's five scenarios.

    simulated_costs_test.py FOPID_TUNE SOURCE_DIR

Each case runs `fopid_tune simulate --gains G --out DIR FLAGS` (or `eval` with --uncertainty, whose
draws have no traces) and the model on the scenario files of SOURCE_DIR/scenarios with the flags
applied as docs/model.md and `--help` describe them, not as the tool recorded them. Per scenario:
where both runs converge, the cost and the control effort (§8) agree to 1e-9 relative; where one
diverges, both diverge at the same sample (an unstable run amplifies rounding exponentially, so
two correct implementations part by more than rounding before they stop).
"""
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fopid_model  # noqa: E402  (beside this file)

IDS = ["circle", "s_shape", "lemniscate", "line", "line_disturbed"]
TOLERANCE = 1e-9

PAPER = (5.7632, 0.005596, 3.296, 0.893, 0.394)  # Table 1's optimum
INITIAL = (1, 1, 1, 0.7, 0.1)  # Table 1's initial value: diverges everywhere
OPTIMUM = (20, 5, 9.5068304510184056, 0, 0.67235029850521533)  # the unlimited optimum, on the box's edges
TAU_OPTIMUM = (1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264, 0.28606808092064229)
MID = (10, 0.5, 5, 0.5, 0.5)
PID = (3, 2, 1, 1, 1)  # the integer PID: some scenarios diverge, some do not
OFFSET_UNTUNED = (4, 0.5, 4, 0.9, 0.8)  # docs/model.md §9's reference figure

# A robot that replaces every scenario's (--robot), written into the test's folder, and one
# drawn plant (drawn_plant.json beside this file: §7, every parameter off its nominal value, a
# torque limit, no noise).
ROBOT = {"mass_kg": 0.8, "inertia_kg_m2": 0.3, "half_axle_m": 0.12, "wheel_radius_m": 0.035, "cg_offset_m": 0.02,
         "tau_max_N_m": None}
DRAWN_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "drawn_plant.json")

# (name, flags, gain sets, scenario ids): every law, operator and model flag the tool tunes with.
CASES = [
    ("paper law, gl, IAE", [], [PAPER, OPTIMUM, MID, INITIAL, PID], IDS),
    ("gl_fft", ["--fractional", "gl_fft"], [PAPER], IDS),
    ("ise", ["--criterion", "ise"], [MID], ["circle", "line_disturbed"]),
    ("itae, --error-cap 2", ["--criterion", "itae", "--error-cap", "2"], [MID, PID], ["s_shape", "line"]),
    ("itse", ["--criterion", "itse"], [MID], ["lemniscate", "line"]),
    ("--tau-max 0.5", ["--tau-max", "0.5"], [TAU_OPTIMUM, PAPER], IDS),
    ("gl_short", ["--fractional", "gl_short"], [PAPER, OPTIMUM], IDS),
    ("gl_short --memory-length 40", ["--fractional", "gl_short", "--memory-length", "40"], [MID], ["circle", "line"]),
    ("gl_blocked", ["--fractional", "gl_blocked"], [PAPER], IDS),
    ("gl_blocked --memory-length 100 --block-length 25",
     ["--fractional", "gl_blocked", "--memory-length", "100", "--block-length", "25"], [PAPER, MID], IDS),
    ("oustaloup", ["--fractional", "oustaloup"], [PAPER, OPTIMUM], IDS),
    ("oustaloup --oustaloup-order 12 --band-low 0.001 --band-high 20",
     ["--fractional", "oustaloup", "--oustaloup-order", "12", "--band-low", "0.001", "--band-high", "20"],
     [PAPER], IDS),
    ("oustaloup --oustaloup-order 2 --band-low 0.05 --band-high 5",
     ["--fractional", "oustaloup", "--oustaloup-order", "2", "--band-low", "0.05", "--band-high", "5"],
     [MID], ["circle", "lemniscate"]),
    ("--substeps 3", ["--substeps", "3"], [PAPER], ["s_shape", "line_disturbed"]),
    ("--robot", ["--robot", "{dir}/robot.json"], [PAPER, MID], ["circle", "lemniscate", "line"]),
    ("offset point", ["--controller", "offset_point"], [OFFSET_UNTUNED], IDS),
    ("offset point, --lookahead 0.05", ["--controller", "offset_point", "--lookahead", "0.05"],
     [OFFSET_UNTUNED, PAPER], ["circle", "line"]),
    ("offset point, oustaloup, --tau-max 0.6",
     ["--controller", "offset_point", "--fractional", "oustaloup", "--tau-max", "0.6"], [OFFSET_UNTUNED],
     ["s_shape", "line_disturbed"]),
    ("drawn plant", ["--uncertainty", DRAWN_FILE], [PAPER, OPTIMUM, TAU_OPTIMUM], IDS),
    ("drawn plant, offset point, gl_short",
     ["--uncertainty", DRAWN_FILE, "--controller", "offset_point", "--fractional", "gl_short"],
     [OFFSET_UNTUNED], ["circle", "line_disturbed"]),
    # What a real loop adds (§11) on every operator, and the channel weights (§5). A latency turns
    # most gains not tuned for it into a chaotic loop (two correct implementations then part after
    # a few hundred samples, from rounding); it is here only where the loop stays damped, and with
    # gains tuned for it in tuned_costs_test.py.
    ("gl, --derivative-filter 0.1", ["--derivative-filter", "0.1"], [PAPER, MID], IDS),
    ("gl_fft, --latency 2 --torque-rate-limit 4", ["--fractional", "gl_fft", "--latency", "2", "--torque-rate-limit", "4"],
     [PAPER], IDS),
    ("gl_short, --derivative-filter 0.05 --torque-rate-limit 4",
     ["--fractional", "gl_short", "--derivative-filter", "0.05", "--torque-rate-limit", "4"], [PAPER], IDS),
    ("gl_blocked, --derivative-filter 0.05 --channel-weights 1,2,0.5",
     ["--fractional", "gl_blocked", "--block-length", "7", "--derivative-filter", "0.05", "--channel-weights", "1,2,0.5"],
     [PAPER, MID], IDS),
    ("oustaloup, --derivative-filter 0.05", ["--fractional", "oustaloup", "--derivative-filter", "0.05"],
     [PAPER, MID], IDS),
    ("offset point, oustaloup, --derivative-filter 0.1 --torque-rate-limit 3",
     ["--controller", "offset_point", "--fractional", "oustaloup", "--derivative-filter", "0.1",
      "--torque-rate-limit", "3"], [OFFSET_UNTUNED], IDS),
    ("drawn plant, --derivative-filter 0.1 --latency 1", ["--uncertainty", DRAWN_FILE, "--derivative-filter", "0.1",
                                                         "--latency", "1"], [PAPER], IDS),
]


def flag_values(flags):
    values, i = {}, 0
    while i < len(flags):
        values[flags[i]] = flags[i + 1]
        i += 2
    return values


def model_inputs(flags, source_dir, folder):
    """What the flags mean for the model: the scenarios, the run() keywords and the drawn plant."""
    f = flag_values(flags)
    scenarios = {}
    for sid in IDS:
        with open(os.path.join(source_dir, "scenarios", sid + ".json"), encoding="utf-8") as file:
            scenario = json.load(file)
        if "--robot" in f:
            scenario["robot"] = dict(ROBOT)
        if "--substeps" in f:
            scenario["substeps"] = int(f["--substeps"])
        if "--tau-max" in f:
            scenario["robot"]["tau_max_N_m"] = float(f["--tau-max"])
        scenarios[sid] = scenario
    fractional = {"fractional": f.get("--fractional", "gl")}
    for flag, key, kind in [("--memory-length", "memory_length", int), ("--block-length", "block_length", int),
                            ("--oustaloup-order", "oustaloup_order", int), ("--band-low", "band_low_rad_s", float),
                            ("--band-high", "band_high_rad_s", float)]:
        if flag in f:
            fractional[key] = kind(f[flag])
    keywords = {"criterion": f.get("--criterion", "iae"), "error_cap": float(f.get("--error-cap", 10)),
                "controller": f.get("--controller", "paper"), "lookahead_m": float(f.get("--lookahead", 0.2)),
                "fractional": fractional}
    weights = [float(w) for w in f.get("--channel-weights", "1,1,1").split(",")]
    keywords["loop"] = {"derivative_filter_s": float(f.get("--derivative-filter", 0)),
                        "latency_samples": int(f.get("--latency", 0)),
                        "torque_rate_limit_N_m_s": float(f["--torque-rate-limit"]) if "--torque-rate-limit" in f else None,
                        "channel_weights": tuple(weights)}
    uncertainty = None
    if "--uncertainty" in f:
        with open(f["--uncertainty"], encoding="utf-8") as file:
            uncertainty = json.load(file)
    return scenarios, keywords, uncertainty


def model_run(scenario, gains, keywords, uncertainty):
    plant = fopid_model.drawn_plant(uncertainty, scenario) if uncertainty else None
    return fopid_model.run(scenario, gains, plant=plant, **keywords)


def tool_runs(tool, flags, gains, ids, folder, tag):
    """{scenario id: (cost, diverged_at_sample or None, effort or None)} from fopid_tune."""
    gains_text = ",".join(repr(float(g)) for g in gains)
    common = ["--scenario", ",".join(ids)] + flags
    if "--uncertainty" in flags:
        # One draw: every draw of a set of fixed values is the same plant.
        line = json.dumps(dict(zip(["Kp", "Ki", "Kd", "a", "b"], gains))) + "\n"
        answer = subprocess.run([tool, "eval", "--samples", "1", "--risk", "mean", "--threads", "1"] + common, input=line, check=True,
                                capture_output=True, text=True).stdout
        return {sid: (cost, None, None) for sid, cost in json.loads(answer)["scenarios"].items()}
    out = os.path.join(folder, tag)
    subprocess.run([tool, "simulate", "--gains", gains_text, "--out", out] + common, check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "metrics.json"), encoding="utf-8") as file:
        metrics = json.load(file)["scenarios"]
    return {sid: (m["cost"], m["diverged_at_sample"], m["effort"]) for sid, m in metrics.items()}


def relative(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def check_case(tool, source_dir, folder, index):
    """The report lines of CASES[index] and whether it failed."""
    name, flags, gain_sets, ids = CASES[index]
    flags = [w.replace("{dir}", folder) for w in flags]
    scenarios, keywords, uncertainty = model_inputs(flags, source_dir, folder)
    lines, failed = [], False
    for g, gains in enumerate(gain_sets):
        recorded = tool_runs(tool, flags, gains, ids, folder, f"case{index}-{g}")
        for sid in ids:
            model = model_run(scenarios[sid], gains, keywords, uncertainty)
            cost, sample, effort = recorded[sid]
            tool_diverged = sample is not None and sample >= 0
            what = f"{name}: {sid} {gains}:"
            if sample is None and model.diverged:
                # eval says only whether the objective diverged: compare the cost loosely.
                ok, text = relative(model.cost, cost) <= 1e-3, f"diverges in the model; cost {model.cost:.12g} " \
                                                              f"against {cost:.12g}"
            elif model.diverged or tool_diverged:
                ok = model.diverged_at_sample == sample
                text = (f"diverges at sample {model.diverged_at_sample} in the model, {sample} in fopid_tune "
                        f"(cost {model.cost:.12g} against {cost:.12g}, relative difference "
                        f"{relative(model.cost, cost):.1e})")
            else:
                differences = [relative(model.cost, cost)] + ([relative(model.effort, effort)] if effort else [])
                ok = max(differences) <= TOLERANCE
                text = (f"cost {model.cost:.15g} against {cost:.15g}, relative difference {differences[0]:.1e}"
                        + (f"; effort {model.effort:.15g} against {effort:.15g}, {differences[1]:.1e}" if effort else "")
                        + f" (tolerance {TOLERANCE:g})")
            failed = failed or not ok
            lines.append(f"{what} {text}{'' if ok else '  FAILED'}")
    return lines, failed


def main():
    tool, source_dir = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as folder:
        with open(os.path.join(folder, "robot.json"), "w", encoding="utf-8") as file:
            json.dump(ROBOT, file)
        workers = max(1, min(len(CASES), os.cpu_count() or 1))
        with concurrent.futures.ProcessPoolExecutor(workers) as pool:
            outcomes = list(pool.map(check_case, [tool] * len(CASES), [source_dir] * len(CASES),
                                     [folder] * len(CASES), range(len(CASES))))
    failed = False
    for lines, case_failed in outcomes:
        print("\n".join(lines))
        failed = failed or case_failed
    covered = {fopid_model.DEFAULT_FRACTIONAL["fractional"]} | {
        flag_values(flags).get("--fractional", "gl") for _, flags, _, _ in CASES}
    if covered != {"gl", "gl_fft", "gl_short", "gl_blocked", "oustaloup"}:
        print(f"the cases cover the operators {sorted(covered)}, not all five  FAILED")
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
