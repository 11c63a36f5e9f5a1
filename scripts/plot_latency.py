#!/usr/bin/python3
"""Latency of one planning query against the horizon and the number of samples.

usage: plot_latency.py BENCH.json OUT.png

BENCH.json is bench_sampler's --benchmark_out (JSON) with its horizon/ and samples/ benchmarks;
the medians of repeated runs are used where the file has them. Needs matplotlib (Debian's
python3-matplotlib lives in /usr/bin/python3).
"""
import json
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def series(benchmarks, prefix, key):
    """(x, ms, passes) of the benchmarks named prefix + key + ':' + x, medians when aggregated."""
    rows = {}
    for b in benchmarks:
        name = b["name"]
        if not name.startswith(prefix):
            continue
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        x = int(re.search(key + r":(\d+)", name).group(1))
        rows[x] = (b["real_time"], b.get("GFLOP", 0.0))
    xs = sorted(rows)
    return xs, [rows[x][0] for x in xs], [rows[x][1] for x in xs]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        benchmarks = json.load(f)["benchmarks"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, prefix, key, label in ((axes[0], "horizon/", "h", "horizon h (states - 1), n = 5"),
                                   (axes[1], "samples/", "n", "samples n, h = 128")):
        xs, ms, gflop = series(benchmarks, prefix, key)
        if not xs:
            sys.exit(f"{sys.argv[1]}: no {prefix} benchmarks")
        ax.plot(xs, ms, "o-", color="tab:blue", label="median latency")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(xs)
        ax.set_xticklabels([str(x) for x in xs])
        ax.set_xlabel(label)
        ax.set_ylabel("ms per query (cfg-dense, one thread)")
        for x, y in zip(xs, ms):
            ax.annotate(f"{y:.0f}", (x, y), textcoords="offset points", xytext=(0, 6), ha="center", fontsize=8)
        # Linear in x from the smallest point: what proportional cost would give.
        ax.plot(xs, [ms[0] * x / xs[0] for x in xs], "--", color="grey", label="proportional to " + key)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("bench_sampler: one cfg-dense query (12 steps, 3 harmonizing passes)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    print(f"figure: {sys.argv[2]}")


if __name__ == "__main__":
    main()
