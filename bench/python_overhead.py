#!/usr/bin/python3
"""fopid.Problem.evaluate against the C++ call it wraps (EvalSession::evaluate, bench/
eval_session_bench.cpp), on the same batch of 40 candidates and of 1, one thread, the five paper
scenarios: medians side by side, from rounds that alternate the two sides in one run.

Usage: bench/python_overhead.py BUILD [ROUNDS] (BUILD holds eval_session_bench and python/fopid).
"""
import json
import os
import statistics
import subprocess
import sys
import time

build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build")
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
sys.path.insert(0, os.path.join(build, "python"))
import numpy as np  # noqa: E402

import fopid  # noqa: E402


def batch_of(count, problem):
    """The batch of eval_session_bench.cpp, with the same IEEE operations."""
    X = np.empty((count, 5))
    for i in range(count):
        for j, (low, high) in enumerate(problem.bounds):
            u = (((7 * i + 3 * j) % 40) + 0.5) / 40.0
            X[i, j] = low + (high - low) * u
    X[0] = [fopid.paper_gains[k] for k in problem.names]
    return X


def cpp_medians(repetitions):
    """Per batch size, the real time in s of each repetition of the C++ benchmark."""
    done = subprocess.run([os.path.join(build, "eval_session_bench"), "--benchmark_format=json",
                           f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=false"],
                          capture_output=True, text=True, check=True)
    times = {}
    for b in json.loads(done.stdout)["benchmarks"]:
        if b.get("run_type") == "iteration":
            size = int(b["name"].split("candidates:")[1].split("/")[0])
            scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
            times.setdefault(size, []).append(b["real_time"] * scale)
    return times


def python_times(problem, X, repetitions, minimum_s=0.5):
    """Seconds per call of problem.evaluate(X), each repetition the mean over >= minimum_s."""
    out = []
    for _ in range(repetitions):
        calls, start = 0, time.perf_counter()
        while True:
            problem.evaluate(X)
            calls += 1
            elapsed = time.perf_counter() - start
            if elapsed >= minimum_s:
                break
        out.append(elapsed / calls)
    return out


problem = fopid.Problem(scenario="all", threads=1)
cpp, py = {40: [], 1: []}, {40: [], 1: []}
for _ in range(rounds):
    for size, times in cpp_medians(5).items():
        cpp[size] += times
    for size in (40, 1):
        py[size] += python_times(problem, batch_of(size, problem), 5)
print(f"fopid {fopid.__version__}, {rounds} rounds x 5 repetitions a side, 1 thread, load "
      f"{os.getloadavg()[0]:.2f}")
print("| batch | C++ EvalSession::evaluate (median) | fopid.Problem.evaluate (median) | difference |")
print("|---|---|---|---|")
for size in (40, 1):
    c, p = statistics.median(cpp[size]), statistics.median(py[size])
    print(f"| {size} | {c * 1e3:.3f} ms | {p * 1e3:.3f} ms | {(p - c) * 1e6:+.1f} µs ({(p / c - 1) * 100:+.2f} %) |")
# What the binding alone costs: a call on an empty batch converts, checks, releases the GIL and calls
# the library, which has nothing to simulate.
empty = statistics.median(python_times(problem, np.empty((0, 5)), 5, minimum_s=0.2))
print(f"binding alone (evaluate on a (0, 5) batch, median): {empty * 1e6:.1f} µs")
