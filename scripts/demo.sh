#!/usr/bin/env bash
# The ompl_ddp demo: everything a new user should see working, with the shipped scenes and
# models, in a few minutes. Writes its files to demo_out/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
ddp=build/ddp
out=demo_out
mkdir -p "$out"
export OPENBLAS_NUM_THREADS=1

echo
echo "== 1. scenes and the straight-line data set (5000 paths per scene)"
for scn in scn1 scn2; do
  $ddp generate --quiet --scene config/scenes/$scn.yaml --paths 5000 --length 32 --seed 0 --out $out/$scn-data.npz
done

echo
echo "== 2. plan across the obstacle with the shipped models, every strategy"
for scn in scn1 scn2; do
  plans=()
  for strategy in cfg-dense cfg-sparse cg cfg-dense+cg cfg-sparse+cg; do
    f=$out/$scn-plan-${strategy//+/_}.json
    $ddp plan --scene config/scenes/$scn.yaml --models models/$scn --query across --strategy $strategy --seed 0 --json > "$f"
    /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('  %-5s %-14s %-8s length %.3f m  min clearance %+.4f m  goal gap %.4f m  %d/%d samples valid  %4.0f ms' % (sys.argv[2], j['strategy'], 'valid' if j['valid'] else 'INVALID', j['length'], j['min_clearance'], j['goal_gap'], j['valid_samples'], j['samples'], j['time_ms']))" "$f" "$scn"
    plans+=("$f")
  done
  /usr/bin/python3 scripts/plot_paths.py config/scenes/$scn.yaml $out/$scn-plans.png "${plans[@]}"
  echo "  figure: $out/$scn-plans.png"
done

echo
echo "== 3. compare with OMPL's planners as their users run them (ompl::tools::Benchmark: 10 crossing queries x 2 runs of 1 s,"
echo "      every planner with the 3.5 cm clearance margin, every path also simplified: the -simplified rows)"
for scn in scn1 scn2; do
  $ddp bench --quiet --scene config/scenes/$scn.yaml --models models/$scn --queries 10 --query-seed 1 \
    --planners cfg-dense,cg,RRTConnect,RRTstar,PRM --time 1 --runs 2 \
    --ompl-seed 1 --out $out/$scn-bench.log --table $out/$scn-bench.md
  echo "  log for ompl_benchmark_statistics / Planner Arena: $out/$scn-bench.log"
done

echo
echo "== 4. execute on the simulated Panda (Cartesian impedance control, replanning after 64 states, scn1 'across', 3.5 cm margin)"
for planner in cfg-dense RRTConnect-simplified; do
  $ddp run --scene config/scenes/scn1.yaml --models models/scn1 --planner $planner --query across --seed 0 \
    --time-limit 30 --log $out/run-$planner.csv --frames $out/run-$planner-frames.png
done

echo
echo "== demo done: files in $out/"
