#!/usr/bin/env python3
"""Parallel efficiency of the MPI evaluator at P ranks, modelled from measured item costs.

Usage: bench/mpi_model.py C_CIRCLE C_S_SHAPE C_LEMNISCATE C_LINE C_LINE_DISTURBED (ms an item,
from bench/item_costs.sh). A batch of items is scheduled longest first onto the least loaded rank
(what the dynamic scheduler does); rank 0 also spends OVERHEAD_US of CPU on every message it sends
or receives, and a batch pays two latencies (the description out, the last answer back) and its
bytes over the bandwidth. Efficiency = one rank's time / (P x the batch's time on P ranks).
"""
import heapq
import sys

LATENCY_S = {"InfiniBand": 2e-6, "10 GbE": 30e-6}
BANDWIDTH_B_S = {"InfiniBand": 10e9, "10 GbE": 1.1e9}
OVERHEAD_S = 5e-6            # rank 0's CPU per message (probe, receive, copy, hand out)
RESULT_BYTES = 8 * 22 * 8    # an item's answer: 8 candidates x 22 numbers
DESCRIPTION_BYTES = 40 * 5 * 8


def batch_time(costs, ranks, threads, network):
    """Seconds for one batch of items with these costs (s) on `ranks` ranks of `threads` threads."""
    slots = [(0.0, r) for r in range(ranks * threads)]
    heapq.heapify(slots)
    for c in sorted(costs, reverse=True):
        t, r = heapq.heappop(slots)
        heapq.heappush(slots, (t + c, r))
    makespan = max(t for t, _ in slots)
    if ranks == 1:
        return makespan
    remote_items = len(costs) * (ranks - 1) / ranks
    chunks = remote_items / threads
    messages = (ranks - 1) + 2 * chunks
    bytes_ = (ranks - 1) * DESCRIPTION_BYTES + remote_items * (RESULT_BYTES + 8)
    lat, bw = LATENCY_S[network], BANDWIDTH_B_S[network]
    return max(makespan, messages * OVERHEAD_S) + 2 * lat + bytes_ / bw / max(1, ranks - 1) + \
        (ranks - 1) * DESCRIPTION_BYTES / bw


def main():
    c = [float(x) * 1e-3 for x in sys.argv[1:6]]
    jobs = {"nominal (40 candidates: 25 items)": [x for x in c for _ in range(5)],
            "robust M=64 (40 x 64 x 5 runs: 1600 items)": [x for x in c for _ in range(320)]}
    for job, costs in jobs.items():
        print(f"## {job}: one rank {sum(costs) * 1e3:.1f} ms a batch")
        for threads in (1, 16):
            for network in LATENCY_S:
                one = batch_time(costs, 1, threads, network)
                row = []
                for ranks in (8, 64, 512):
                    t = batch_time(costs, ranks, threads, network)
                    row.append(f"{ranks:>3} ranks: {one / (ranks * t):5.2f} ({t * 1e3:7.2f} ms)")
                print(f"  {threads:>2} threads a rank, {network:<10}  " + "   ".join(row))


if __name__ == "__main__":
    main()
