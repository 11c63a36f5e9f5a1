#!/usr/bin/python3
"""Median best cost against time, per planner, from ddp bench logs (ompl::tools::Benchmark format).

usage: plot_cost_traces.py OUT.png LOG[,LOG...] [LOG[,LOG...] ...]
       (LOG is a path, or PATH@PLANNER+PLANNER... to take only those planners of it)

Each run's "best cost" progress trace (sampled every 0.05 s by OMPL's Benchmark, and ending with
the run's final cost at the run's end, which a late improvement leaves out of the samples) is divided by
the best cost any run of any planner reached on the same query (run property "query"), and the
median over every run of every log is drawn against time; a run without a solution yet counts as
infinite. Planners without a progress trace (RRTConnect) appear as a marker: the median time and
cost of their simplified path ("time with simplification", "simplified cost") where the log has
them. One panel per argument; logs joined by commas (the same scene and queries, other planners)
share a panel; a planner that two logs of a panel share is named with the second log's time
limit too (a longer budget, say); PATH@A+B takes planners A and B alone from a log (the
planners that a later measurement of the same queries replaces). Each curve ends at its log's
time limit. For each panel it
also prints a table: per planner, the runs whose best
cost came within 5 % of that best and the median time at which they first did, and the median
over all runs, counting a run that never got there as beyond its budget ("> T s").
Needs matplotlib (Debian's python3-matplotlib lives in /usr/bin/python3).
"""
import math
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_log(path):
    """{planner: {"runs": [dict of run properties], "traces": [[(time, cost)]]}} and the experiment name."""
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f]
    planners, i, name, limit = {}, 0, path, math.nan
    while i < len(lines) and not lines[i].endswith(" planners"):
        if lines[i].startswith("Experiment "):
            name = lines[i][len("Experiment "):]
        if lines[i].endswith(" seconds per run"):
            limit = float(lines[i].split()[0])
        i += 1
    count = int(lines[i].split()[0])
    i += 1
    for _ in range(count):
        planner = lines[i].replace("geometric_", "", 1)
        i += 1
        common = int(lines[i].split()[0])
        i += 1 + common
        nprops = int(lines[i].split()[0])
        props = [" ".join(lines[i + 1 + k].split()[:-1]) for k in range(nprops)]
        i += 1 + nprops
        nruns = int(lines[i].split()[0])
        runs = []
        for k in range(nruns):
            values = lines[i + 1 + k].split(";")
            runs.append({p: values[j].strip() for j, p in enumerate(props) if j < len(values)})
        i += 1 + nruns
        traces = []
        if i < len(lines) and lines[i].endswith("progress properties for each run"):
            nprog = int(lines[i].split()[0])
            names = [" ".join(lines[i + 1 + k].split()[:-1]) for k in range(nprog)]
            i += 1 + nprog
            nr = int(lines[i].split()[0])
            cost_at, time_at = names.index("best cost"), names.index("time")
            for k in range(nr):
                trace = []
                for point in lines[i + 1 + k].split(";"):
                    fields = point.split(",")
                    if len(fields) <= max(cost_at, time_at) or fields[time_at] == "":
                        continue
                    cost = float(fields[cost_at]) if fields[cost_at] not in ("", "inf", "nan") else math.inf
                    trace.append((float(fields[time_at]), cost))
                traces.append(trace)
            i += 1 + nr
        while i < len(lines) and lines[i] != ".":
            i += 1
        i += 1
        # The trace is sampled every 0.05 s; an improvement after the last sample is in the run's
        # final cost, which the run held at its end.
        for run, trace in zip(runs, traces):
            final, end = number(run, "final cost"), number(run, "time")
            if math.isfinite(final) and final > 0 and math.isfinite(end) and (not trace or final < trace[-1][1]):
                trace.append((max(end, trace[-1][0]) if trace else end, final))
        planners[planner] = {"runs": runs, "traces": traces, "limit": limit}
    return name, planners


def number(run, key):
    try:
        return float(run.get(key, "nan"))
    except ValueError:
        return math.nan


def best_per_query(planners):
    best = {}
    for data in planners.values():
        for run, trace in zip(data["runs"], data["traces"] or [[]] * len(data["runs"])):
            q = run.get("query", "0")
            costs = [c for _, c in trace] + [number(run, "final cost")]
            costs = [c for c in costs if math.isfinite(c) and c > 0]
            if costs:
                best[q] = min(best.get(q, math.inf), min(costs))
    return best


def first_within(trace, ref, factor=1.05):
    """The first time the trace's cost is within factor x ref, or None."""
    for t, c in trace:
        if math.isfinite(c) and c <= factor * ref:
            return t
    return None


def reach_table(name, planners):
    """Markdown rows: planner, runs within 5 %, median time of those, median over all runs."""
    best = best_per_query(planners)
    print(f"\n{name}: within 5 % of the best cost any run reached on the query\n")
    print("| planner | within 5 % | median time of those (s) | median over all runs (s) |")
    print("| --- | --- | --- | --- |")
    for planner, data in planners.items():
        if not data["traces"]:
            continue
        times, budget = [], data["limit"]
        for run, trace in zip(data["runs"], data["traces"]):
            ref = best.get(run.get("query", "0"), math.nan)
            times.append(first_within(trace, ref) if math.isfinite(ref) else None)
        reached = sorted(t for t in times if t is not None)
        ordered = reached + [math.inf] * (len(times) - len(reached))
        overall = statistics.median(ordered) if ordered else math.nan
        overall_text = f"> {budget:g} (the time limit)" if math.isinf(overall) else f"{overall:.3f}"
        of_those = f"{statistics.median(reached):.3f}" if reached else "—"
        print(f"| {planner} | {len(reached)}/{len(times)} | {of_those} | {overall_text} |")


def panel(ax, name, planners):
    best = best_per_query(planners)
    end = max((t for d in planners.values() for tr in d["traces"] for t, _ in tr), default=2.0)
    grid = [0.05 * (k + 1) for k in range(int(end / 0.05 + 0.5))]
    for planner, data in planners.items():
        if data["traces"]:
            series = []
            for run, trace in zip(data["runs"], data["traces"]):
                ref = best.get(run.get("query", "0"), math.nan)
                row, j, current = [], 0, math.inf
                for t in grid:
                    if t > data["limit"] + 1e-9:
                        break
                    while j < len(trace) and trace[j][0] <= t + 1e-9:
                        current = trace[j][1]
                        j += 1
                    row.append(current / ref if math.isfinite(ref) else math.nan)
                series.append(row)
            steps = min(len(r) for r in series)
            medians = [statistics.median([r[k] for r in series]) for k in range(steps)]
            ax.plot(grid[:steps], medians, label=planner, linestyle="--" if "seeded" not in planner else "-")
        else:
            times = [number(r, "time with simplification") for r in data["runs"]]
            costs = [number(r, "simplified cost") / best.get(r.get("query", "0"), math.nan) for r in data["runs"]]
            pairs = [(t, c) for t, c in zip(times, costs) if math.isfinite(t) and math.isfinite(c)]
            if pairs:
                ax.plot([statistics.median(t for t, _ in pairs)], [statistics.median(c for _, c in pairs)], "k*", markersize=12,
                        label=planner + " + simplify (median)")
    ax.axhline(1.05, color="grey", linewidth=0.8, linestyle=":")
    ax.set_xscale("log")
    ax.set_ylim(0.95, 3.5)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("median best cost / best of the query")
    ax.set_title(name)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    logs = sys.argv[2:]
    fig, axes = plt.subplots(1, len(logs), figsize=(5.5 * len(logs), 4.5), squeeze=False)
    for ax, arg in zip(axes[0], logs):
        planners, name = {}, ""
        for log in arg.split(","):
            path, _, chosen = log.partition("@")
            log_name, more = read_log(path)
            if chosen:
                wanted = chosen.split("+")
                missing = [p for p in wanted if p not in more]
                if missing:
                    sys.exit(f"{path}: no planner {', '.join(missing)} (it has: {', '.join(more)})")
                more = {p: more[p] for p in wanted}
            name = name or log_name
            for planner, data in more.items():
                key = planner if planner not in planners else f"{planner} ({data['limit']:g} s runs)"
                planners[key] = data
        panel(ax, name, planners)
        reach_table(name, planners)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)
    print(f"figure: {sys.argv[1]}")


if __name__ == "__main__":
    main()
