#!/usr/bin/env python3
"""CTest independent_model_costs: short tuning runs of fopid_tune (both laws, limits, criteria, the loop
elements of docs/model.md §11 and channel weights), each result's recorded costs re-computed by the
independent model (fopid_model.py, docs/model.md written out a second time).

    tuned_costs_test.py FOPID_TUNE

The runs cover both laws, every fractional operator, a torque limit, every criterion and a robust
run on one drawn plant (drawn_plant.json). Table 1's rows (sums over the scenarios): where every
run converges the two implementations agree to rounding (1e-9 relative here; issue 11's bar is
1e-3); a row where some scenario diverges gets 1e-2, since an unstable run amplifies rounding
exponentially. Scenario by scenario (the metrics a nominal result records for each optimum and
the paper's gains): cost and control effort to 1e-9 where the run converges, and the same
divergence sample where it does not.
"""
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import fopid_model  # noqa: E402  (beside this file)

TOLERANCE = 1e-9
RUNS = {
    "offset_point": ["--controller", "offset_point", "--budget", "200"],
    "offset_point_limited": ["--controller", "offset_point", "--lookahead", "0.3", "--tau-max", "0.5",
                             "--budget", "200"],
    "offset_point_ise_fft": ["--controller", "offset_point", "--scenario", "s_shape,lemniscate", "--criterion", "ise",
                             "--fractional", "gl_fft", "--budget", "100"],
    "paper_itae": ["--scenario", "circle,line_disturbed", "--criterion", "itae", "--error-cap", "2",
                   "--budget", "100"],
    "paper_iae_all": ["--scenario", "all", "--budget", "60"],
    "paper_tau_max_gl_short": ["--scenario", "all", "--tau-max", "0.5", "--fractional", "gl_short",
                               "--memory-length", "150", "--budget", "40"],
    "paper_oustaloup_itse": ["--scenario", "circle,s_shape,lemniscate", "--fractional", "oustaloup", "--criterion",
                             "itse", "--budget", "40"],
    "paper_gl_blocked": ["--scenario", "lemniscate,line_disturbed", "--fractional", "gl_blocked", "--block-length",
                         "7", "--budget", "40"],
    "robust_drawn_plant": ["--scenario", "all", "--uncertainty", os.path.join(HERE, "drawn_plant.json"),
                           "--samples", "2", "--risk", "cvar:0.5", "--validate", "0", "--budget", "40"],
    # What a real loop adds (docs/model.md §11) and the channel weights (§5).
    "paper_every_loop_element": ["--scenario", "lemniscate,line_disturbed", "--derivative-filter", "0.1", "--latency",
                                 "1", "--torque-rate-limit", "5", "--budget", "100"],
    "offset_point_filter_limit": ["--controller", "offset_point", "--scenario", "s_shape,line", "--derivative-filter",
                                  "0.05", "--tau-max", "0.5", "--budget", "100"],
    "offset_point_latency_weights": ["--controller", "offset_point", "--scenario", "lemniscate,circle", "--latency", "1",
                                     "--channel-weights", "1,2,0.25", "--criterion", "ise", "--budget", "100"],
    "paper_weights_rate": ["--scenario", "lemniscate", "--channel-weights", "0.5,1,3", "--torque-rate-limit", "0.8",
                           "--budget", "100"],
    # The derivative filter on the other operators: their two parts taken apart (§11).
    "oustaloup_filter_latency": ["--scenario", "circle,lemniscate", "--fractional", "oustaloup", "--derivative-filter",
                                 "0.05", "--latency", "1", "--budget", "100"],
    "gl_blocked_short_filter": ["--scenario", "s_shape,line", "--fractional", "gl_blocked", "--block-length", "7",
                                "--derivative-filter", "0.1", "--torque-rate-limit", "3", "--budget", "40"],
}


def check_run(tool, folder, name):
    """The report lines of the tuning run RUNS[name] and whether one failed."""
    lines, failed = [], False

    def report(ok, line):
        nonlocal failed
        failed = failed or not ok
        lines.append(line + ("" if ok else "  FAILED"))

    out = os.path.join(folder, name + ".json")
    subprocess.run([tool, "--quiet", "--seed", "3", "--threads", "1", "--out", out] + RUNS[name], check=True,
                   stdout=subprocess.DEVNULL)
    with open(out, encoding="utf-8") as f:
        result = json.load(f)
    for row, (model, diverged), recorded in fopid_model.result_costs(result):
        tolerance = 1e-2 if diverged else TOLERANCE
        difference = abs(model - recorded) / abs(recorded)
        report(difference <= tolerance, f"{name}: {row}: model {model:.12g}, fopid_tune {recorded:.12g}, "
               f"relative difference {difference:.2e} (tolerance {tolerance:g})")
    if result.get("robust") is None:
        for row, sid, model, metrics in fopid_model.result_scenario_runs(result):
            if model.diverged or metrics["diverged"]:
                report(model.diverged_at_sample == metrics["diverged_at_sample"],
                       f"{name}: {row}, {sid}: diverges at sample {model.diverged_at_sample} in the model, "
                       f"{metrics['diverged_at_sample']} in fopid_tune")
                continue
            differences = [abs(model.cost - metrics["cost"]) / metrics["cost"],
                           abs(model.effort - metrics["effort"]) / metrics["effort"]]
            report(max(differences) <= TOLERANCE,
                   f"{name}: {row}, {sid}: cost {model.cost:.12g} against {metrics['cost']:.12g}, effort "
                   f"{model.effort:.12g} against {metrics['effort']:.12g}, relative differences "
                   f"{differences[0]:.1e} and {differences[1]:.1e} (tolerance {TOLERANCE:g})")
    if name.startswith("offset_point") and result["settings"]["controller"]["type"] != "offset_point":
        report(False, f"{name}: the result does not record the offset point")
    return lines, failed


def main():
    tool = sys.argv[1]
    with tempfile.TemporaryDirectory() as folder:
        with concurrent.futures.ProcessPoolExecutor(max(1, min(len(RUNS), os.cpu_count() or 1))) as pool:
            outcomes = list(pool.map(check_run, [tool] * len(RUNS), [folder] * len(RUNS), list(RUNS)))
    for lines, _ in outcomes:
        print("\n".join(lines))
    return 1 if any(failed for _, failed in outcomes) else 0


if __name__ == "__main__":
    sys.exit(main())
