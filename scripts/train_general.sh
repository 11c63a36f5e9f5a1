#!/usr/bin/env bash
# Makes the general model (models/general: one dense model that plans in any scene of the
# workspace) with its recipe, unattended: 200000 straight paths over 2000 random scenes of the
# workspace (scene seed 7: cuboids, walls, tables, boxes and spheres; ddp generate --scenes), the
# dense model with the distance field as its scene input, trained 40000 steps on one thread with
# a resumable checkpoint every 4000 steps and a snapshot every 8000. Resumable: run it again after
# a kill and the data set is kept and the training continues from its last checkpoint.
#   scripts/train_general.sh OUT_DIR
# Work files (data set, log, snapshots) go to OUT_DIR/work/. Environment: STEPS (default 40000),
# SCENES (default 2000), PATHS (default 200000), SCENE_INPUT (default distance; or distance-global),
# DDP (the ddp binary).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 OUT_DIR" >&2; exit 2; }
out=$1
root=$(cd "$(dirname "$0")/.." && pwd)
ddp=${DDP:-$root/build/ddp}
steps=${STEPS:-40000}
scenes=${SCENES:-2000}
paths=${PATHS:-200000}
scene_input=${SCENE_INPUT:-distance}
case "$scene_input" in distance|distance-global) ;; *) echo "$0: SCENE_INPUT=$scene_input: expected distance or distance-global" >&2; exit 2 ;; esac
for v in steps scenes paths; do
  [[ ${!v} =~ ^[1-9][0-9]*$ ]] || { echo "$0: ${v^^}=${!v}: expected a whole number >= 1" >&2; exit 2; }
done
[ -x "$ddp" ] || { echo "$0: $ddp: build first (sudo bash scripts/setup.sh build)" >&2; exit 1; }
export OPENBLAS_NUM_THREADS=1
work=$out/work
mkdir -p "$work"
start=$(date +%s)

echo "== data set ($paths straight paths over $scenes random scenes, scene seed 7)"
[ -f "$work/data.npz" ] || "$ddp" generate --scenes "random:$scenes" --scene-seed 7 --paths "$paths" --length 64 --seed 0 \
  --out "$work/data.npz"

# The recipe is ddp train's defaults with the distance field as the scene input
# (models/README.md, "The general model").
echo "== training ($steps steps, one thread); log in $work/dense.log"
"$ddp" train --data "$work/data.npz" --reward dense --out "$work/dense.ckpt" --steps "$steps" --scene-input "$scene_input" \
  --snapshot-every 8000 --checkpoint-every 4000 --threads 1 --resume > "$work/dense.log" 2>&1 \
  || { echo "$0: the training failed; see $work/dense.log" >&2; exit 1; }
tail -c 400 "$work/dense.log" | tr '\r' '\n' | tail -2
cp "$work/dense.ckpt" "$out/dense.ckpt"
echo "== done in $(( ($(date +%s) - start) / 60 )) min: $out/dense.ckpt"
