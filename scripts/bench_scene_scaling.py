#!/usr/bin/python3
"""Cost of the collision world against scene size: runs build/benchmarks/bench_world, prints a
markdown table of the medians and draws docs/figures/scene_scaling.png.

    scripts/bench_scene_scaling.py [--bench build/benchmarks/bench_world] [--repetitions 3]
                                   [--out docs/figures/scene_scaling.png]

Left: one signed-distance query (random points of the workspace), right: `ddp generate`'s
straight-line data set (data::generateDataset, 65 states a path) in paths/s, each for 1 to
10 000 spheres of 1 mm and for a closed mesh of 10^2 to 10^5 triangles, with one box (scn1's)
as the reference.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def run(bench, repetitions):
    out = subprocess.run([bench, "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
                          "--benchmark_report_aggregates_only=true"], check=True, capture_output=True, text=True)
    rows = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        kind, _, arg = name.partition("/")
        rows[(kind, int(arg) if arg else 1)] = b
    return rows


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", default=os.path.join(root, "build/benchmarks/bench_world"))
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(root, "docs/figures/scene_scaling.png"))
    a = ap.parse_args()
    if not os.access(a.bench, os.X_OK):
        sys.exit("%s: not built (cmake --build build --target bench_world)" % a.bench)
    rows = run(a.bench, a.repetitions)

    def ns(kind, n):  # CPU time of one query, ns
        return rows[(kind, n)]["cpu_time"]

    def rate(kind, n):
        return rows[(kind, n)]["paths_per_s"]

    box_ns, box_rate = ns("BM_DistanceBox", 1), rate("BM_GenerateBox", 1)
    spheres = sorted(n for k, n in rows if k == "BM_DistanceSpheres")
    meshes = sorted(n for k, n in rows if k == "BM_DistanceMesh")
    print("| scene | one distance query | `ddp generate` paths/s | of the one-box rate |")
    print("| --- | --- | --- | --- |")
    print("| one box | %.0f ns | %.0f | 100 %% |" % (box_ns, box_rate))
    for n in spheres:
        print("| %d spheres | %.0f ns | %.0f | %.0f %% |" % (n, ns("BM_DistanceSpheres", n), rate("BM_GenerateSpheres", n),
                                                           100 * rate("BM_GenerateSpheres", n) / box_rate))
    for n in meshes:
        print("| mesh of %d triangles | %.0f ns | %.0f | %.0f %% |" % (n, ns("BM_DistanceMesh", n), rate("BM_GenerateMesh", n),
                                                                       100 * rate("BM_GenerateMesh", n) / box_rate))

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.loglog(spheres, [ns("BM_DistanceSpheres", n) / 1000 for n in spheres], "o-", label="spheres (count)")
    left.loglog(meshes, [ns("BM_DistanceMesh", n) / 1000 for n in meshes], "s-", label="one mesh (triangles)")
    left.axhline(box_ns / 1000, color="gray", ls=":", label="one box")
    left.set_xlabel("obstacles, or triangles of the mesh")
    left.set_ylabel("one signed-distance query (µs)")
    left.set_title("distance query")
    right.loglog(spheres, [rate("BM_GenerateSpheres", n) for n in spheres], "o-", label="spheres (count)")
    right.loglog(meshes, [rate("BM_GenerateMesh", n) for n in meshes], "s-", label="one mesh (triangles)")
    right.axhline(box_rate, color="gray", ls=":", label="one box")
    right.axhline(0.2 * box_rate, color="gray", ls="--", lw=0.8, label="20 % of one box")
    right.set_xlabel("obstacles, or triangles of the mesh")
    right.set_ylabel("paths/s (65 states)")
    right.set_title("ddp generate")
    for ax in (left, right):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Collision world against scene size (median of %d, one thread)" % a.repetitions)
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    fig.savefig(a.out, dpi=110)
    print("\nwrote %s" % a.out)


if __name__ == "__main__":
    main()
