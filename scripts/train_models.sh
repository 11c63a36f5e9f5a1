#!/usr/bin/env bash
# Makes the diffusion models of one scene with the shipped recipe, unattended: the straight-line
# data set, the dense and the sparse model (trained side by side, one thread each), the choice
# of each model's snapshot by validation, OUT_DIR/{dense,sparse}.ckpt, and the distilled model
# OUT_DIR/fast.ckpt (ddp distill --end-input: the chosen dense model's short paths learned by a
# student that sees both ends; the preset distilled samples it). Resumable: run it again after
# a kill and each training continues from its last checkpoint.
#   scripts/train_models.sh SCENE.yaml OUT_DIR
# Work files (data set, logs, snapshots) go to OUT_DIR/work/. Environment: STEPS (training
# steps of the dense model, default 20000), SPARSE_STEPS (of the sparse model, default 8000),
# PATHS (data set size, default 60000), VALIDATION (validation queries a snapshot, default 100),
# DISTILL_QUERIES (teacher queries of the distilled model, default 2000; 0 = no distilled model),
# DISTILL_STEPS (its training steps, default 8000), DDP (the ddp binary).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 SCENE.yaml OUT_DIR" >&2; exit 2; }
scene=$1 out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
ddp=${DDP:-$root/build/ddp}
steps=${STEPS:-20000}
sparse_steps=${SPARSE_STEPS:-8000}
paths=${PATHS:-60000}
queries=${VALIDATION:-100}
distill_queries=${DISTILL_QUERIES:-2000}
distill_steps=${DISTILL_STEPS:-8000}
[[ $queries =~ ^[1-9][0-9]*$ ]] || { echo "$0: VALIDATION=$queries: expected a number of queries >= 1" >&2; exit 2; }
[[ $distill_queries == 0 || ( $distill_queries =~ ^[1-9][0-9]*$ && $distill_queries -ge 2 ) ]] ||
  { echo "$0: DISTILL_QUERIES=$distill_queries: expected 0 (none) or a number of queries >= 2" >&2; exit 2; }
[[ $distill_steps =~ ^[1-9][0-9]*$ ]] || { echo "$0: DISTILL_STEPS=$distill_steps: expected a number of steps >= 1" >&2; exit 2; }
[ -f "$scene" ] || { echo "$0: $scene: no such scene file" >&2; exit 1; }
[ -x "$ddp" ] || { echo "$0: $ddp: build first (sudo bash scripts/setup.sh build)" >&2; exit 1; }
export OPENBLAS_NUM_THREADS=1
work=$out/work
mkdir -p "$work"
start=$(date +%s)

echo "== data set ($paths straight paths)"
[ -f "$work/data.npz" ] || "$ddp" generate --quiet --scene "$scene" --paths "$paths" --length 64 --seed 0 --out "$work/data.npz"

# The recipe is ddp train's defaults (models/README.md, "The recipe"); the two models differ
# only in their steps and, for the sparse one, a 4 cm margin in its labels. Each keeps five
# (dense) or four (sparse) snapshots for the choice below and a resumable checkpoint every
# snapshot (sparse) or half snapshot (dense).
echo "== training dense ($steps steps) and sparse ($sparse_steps steps) side by side; logs in $work/"
dense_every=$(( (steps + 4) / 5 ))
sparse_every=$(( (sparse_steps + 3) / 4 ))
"$ddp" train --data "$work/data.npz" --reward dense --out "$work/dense.ckpt" --steps "$steps" \
  --snapshot-every "$dense_every" --checkpoint-every $(( dense_every % 2 == 0 ? dense_every / 2 : dense_every )) --resume \
  > "$work/dense.log" 2>&1 &
"$ddp" train --data "$work/data.npz" --reward sparse --out "$work/sparse.ckpt" --steps "$sparse_steps" --sparse-margin 0.04 \
  --snapshot-every "$sparse_every" --checkpoint-every "$sparse_every" --resume \
  > "$work/sparse.log" 2>&1 &
fail=0
for job in $(jobs -p); do wait "$job" || fail=1; done
[ $fail -eq 0 ] || { echo "$0: a training failed; see $work/*.log" >&2; exit 1; }

# The choice of each model's snapshot by validation (ddp select: VALIDATION crossing queries of
# the validation seed 1000, cfg-REWARD with the sampler's defaults; of the snapshots within 2 %
# of the queries of the most valid, the smallest jumps into the pinned states). Each result is
# kept beside its snapshot, so a rerun plans only what changed. Side by side, one thread each.
echo "== validation of the snapshots ($queries queries each)"
for reward in dense sparse; do
  snapshots=()
  for f in "$work/$reward.ckpt".step*; do case $f in *.val*) ;; *) snapshots+=("$f") ;; esac; done
  "$ddp" select --scene "$scene" --strategy "cfg-$reward" --queries "$queries" --query-seed 1000 --quiet \
    --out "$out/$reward.ckpt" "${snapshots[@]}" > "$work/select-$reward.log" 2>&1 &
done
fail=0
for job in $(jobs -p); do wait "$job" || fail=1; done
cat "$work/select-dense.log" "$work/select-sparse.log"
[ $fail -eq 0 ] || { echo "$0: a validation failed" >&2; exit 1; }
# The distilled model (models/README.md, "A student that sees both ends"): the chosen dense
# model plans DISTILL_QUERIES random queries (half crossing) with the sampler's defaults, its
# paths re-timed (--retime: the free states spread evenly along each path); of each batch the
# valid paths within 1 % of its shortest valid one train a student from its weights that also
# reads both pinned ends. The teacher is kept as work/fast.teacher.ckpt: when another
# dense model was chosen, the student is made again from its paths; else a finished student is
# kept and an unfinished one resumed.
made="$out/dense.ckpt, $out/sparse.ckpt"
if [ "$distill_queries" -eq 0 ]; then
  echo "== no distilled model (DISTILL_QUERIES=0)"
else
echo "== distilled model ($distill_queries teacher queries, $distill_steps steps); log in $work/fast.log"
if ! cmp -s "$out/dense.ckpt" "$work/fast.teacher.ckpt"; then
  rm -f "$work/fast.ckpt" "$work/fast.ckpt.train" "$work/fast.ckpt.paths.npz" "$out/fast.ckpt"
  cp "$out/dense.ckpt" "$work/fast.teacher.ckpt"
fi
if [ -f "$out/fast.ckpt" ]; then
  echo "kept: $out/fast.ckpt (of the same teacher)"
else
  "$ddp" distill --quiet --scene "$scene" --teacher "$work/fast.teacher.ckpt" --out "$work/fast.ckpt" --queries "$distill_queries" \
    --train-steps "$distill_steps" --checkpoint-every $(( distill_steps < 1000 ? distill_steps : 1000 )) --threads 1 \
    --end-input --keep-within 0.01 --end-weight 16 --retime --resume > "$work/fast.log" 2>&1 || { echo "$0: the distillation failed; see $work/fast.log" >&2; exit 1; }
  cat "$work/fast.log"
  cp "$work/fast.ckpt" "$out/fast.ckpt"
fi
made="$made, $out/fast.ckpt"
fi
echo "== done in $(( ($(date +%s) - start) / 60 )) min: $made"
