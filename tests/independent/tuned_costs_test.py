#!/usr/bin/env python3
"""CTest independent_model_costs: short tuning runs of fopid_tune (both laws, limits, criteria, the loop
elements of docs/model.md §11 and channel weights), each result's recorded costs re-computed by the
independent model (fopid_model.py, docs/model.md written out a second time).

    tuned_costs_test.py FOPID_TUNE

The optimum of every run converges, so the two implementations must agree to rounding (1e-9
relative here; issue 11's bar is 1e-3); the initial point and the paper's gains diverge under the
offset point, where rounding is amplified exponentially, so those rows get 1e-2.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fopid_model  # noqa: E402  (beside this file)

RUNS = {
    "offset_point": ["--controller", "offset_point", "--budget", "200"],
    "offset_point_limited": ["--controller", "offset_point", "--lookahead", "0.3", "--tau-max", "0.5",
                             "--budget", "200"],
    "offset_point_ise_fft": ["--controller", "offset_point", "--scenario", "s_shape,lemniscate", "--criterion", "ise",
                             "--fractional", "gl_fft", "--budget", "100"],
    "paper_itae": ["--scenario", "circle,line_disturbed", "--criterion", "itae", "--error-cap", "2",
                   "--budget", "100"],
    # What a real loop adds (docs/model.md §11) and the channel weights (§5).
    "paper_every_loop_element": ["--scenario", "lemniscate,line_disturbed", "--derivative-filter", "0.1", "--latency",
                                 "1", "--torque-rate-limit", "5", "--budget", "100"],
    "offset_point_filter_limit": ["--controller", "offset_point", "--scenario", "s_shape,line", "--derivative-filter",
                                  "0.05", "--tau-max", "0.5", "--budget", "100"],
    "offset_point_latency_weights": ["--controller", "offset_point", "--scenario", "lemniscate,circle", "--latency", "1",
                                     "--channel-weights", "1,2,0.25", "--criterion", "ise", "--budget", "100"],
    "paper_weights_rate": ["--scenario", "lemniscate", "--channel-weights", "0.5,1,3", "--torque-rate-limit", "0.8",
                           "--budget", "100"],
}


def main():
    tool = sys.argv[1]
    failed = False
    with tempfile.TemporaryDirectory() as folder:
        for name, flags in RUNS.items():
            out = os.path.join(folder, name + ".json")
            subprocess.run([tool, "--quiet", "--seed", "3", "--threads", "1", "--out", out] + flags, check=True,
                           stdout=subprocess.DEVNULL)
            with open(out, encoding="utf-8") as f:
                result = json.load(f)
            for row, (model, diverged), recorded in fopid_model.result_costs(result):
                tolerance = 1e-2 if diverged else 1e-9
                difference = abs(model - recorded) / abs(recorded)
                ok = difference <= tolerance
                failed = failed or not ok
                print(f"{name}: {row}: model {model:.12g}, fopid_tune {recorded:.12g}, "
                      f"relative difference {difference:.2e} (tolerance {tolerance:g}){'' if ok else '  FAILED'}")
            if name.startswith("offset_point") and result["settings"]["controller"]["type"] != "offset_point":
                print(f"{name}: the result does not record the offset point  FAILED")
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
