#!/usr/bin/env bash
# Makes the diffusion models of one scene with the shipped recipe, unattended: the straight-line
# data set, the dense and the sparse model (trained side by side, one thread each), the choice
# of each model's snapshot by validation, and OUT_DIR/{dense,sparse}.ckpt. Resumable: run it
# again after a kill and each training continues from its last checkpoint.
#   scripts/train_models.sh SCENE.yaml OUT_DIR
# Work files (data set, logs, snapshots) go to OUT_DIR/work/. Environment: STEPS (training
# steps of the dense model, default 20000), SPARSE_STEPS (of the sparse model, default 8000),
# PATHS (data set size, default 60000), VALIDATION (validation queries a snapshot, default 100),
# DDP (the ddp binary).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 SCENE.yaml OUT_DIR" >&2; exit 2; }
scene=$1 out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
ddp=${DDP:-$root/build/ddp}
steps=${STEPS:-20000}
sparse_steps=${SPARSE_STEPS:-8000}
paths=${PATHS:-60000}
queries=${VALIDATION:-100}
[[ $queries =~ ^[1-9][0-9]*$ ]] || { echo "$0: VALIDATION=$queries: expected a number of queries >= 1" >&2; exit 2; }
[ -f "$scene" ] || { echo "$0: $scene: no such scene file" >&2; exit 1; }
[ -x "$ddp" ] || { echo "$0: $ddp: build first (sudo bash scripts/setup.sh build)" >&2; exit 1; }
export OPENBLAS_NUM_THREADS=1
work=$out/work
mkdir -p "$work"
start=$(date +%s)

# The recipe (models/README.md): straight lines of 65 states, the Eq-Net over positions,
# orientations by progress, x0 prediction with min-SNR weighting, pauses at one or both ends
# and free waits at both.
recipe=(--arch eqnet --dim 64 --blocks 4 --kernel 5 --orientation progress --prediction x0
        --loss-weighting min-snr --min-snr-gamma 5 --batch 32 --lr 2e-4 --ema 0.995 --diffusion-steps 200
        --cond-dropout 0.25 --inpaint-prob 0.5 --max-inpaint 8 --pause-both 0.5 --free-pause 24
        --free-pause-start 8 --seed 0 --threads 1)

echo "== data set ($paths straight paths)"
[ -f "$work/data.npz" ] || "$ddp" generate --quiet --scene "$scene" --paths "$paths" --length 64 --seed 0 --out "$work/data.npz"

echo "== training dense ($steps steps) and sparse ($sparse_steps steps) side by side; logs in $work/"
# The sparse model labels states closer than 4 cm to an obstacle as collisions (--sparse-margin)
# and trains SPARSE_STEPS (default 8000): its validity peaks early.
for reward in dense sparse; do
  # Snapshots: five of the dense model (every 4000 of 20000), four of the sparse one (every 2000);
  # a resumable checkpoint every 2000 steps (half a dense snapshot interval).
  every=$(( (steps + 4) / 5 ))
  extra=(--steps "$steps" --snapshot-every "$every" --checkpoint-every $(( every % 2 == 0 ? every / 2 : every )))
  if [ $reward = sparse ]; then
    every=$(( (sparse_steps + 3) / 4 ))
    extra=(--steps "$sparse_steps" --snapshot-every "$every" --checkpoint-every "$every" --sparse-margin 0.04)
  fi
  "$ddp" train --data "$work/data.npz" --reward $reward --out "$work/$reward.ckpt" "${recipe[@]}" "${extra[@]}" --resume \
    > "$work/$reward.log" 2>&1 &
done
fail=0
for job in $(jobs -p); do wait "$job" || fail=1; done
[ $fail -eq 0 ] || { echo "$0: a training failed; see $work/*.log" >&2; exit 1; }

# Validation: VALIDATION (default 100) crossing queries drawn with the validation seed 1000
# (reports use seed 1), cfg-REWARD with the sampler's defaults (README, "Sampling": w = 3 then
# 1.2, particle resampling, no re-timing). Of the snapshots within 2 % of the queries of the most
# valid one, the one with the smallest sum of the model's own goal and start gaps wins: validity
# alone ranks snapshots by noise (a query or two of 100) and would trade a centimetre of jump
# for it (models/README.md has the measurements). Each snapshot's result is kept beside it
# (SNAPSHOT.valN): a rerun evaluates only snapshots newer than their result, or all of them
# when the ddp binary is newer (a changed sampler). The two models' snapshots are validated
# side by side, one thread each.
echo "== validation of the snapshots ($queries queries each)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
validate() {
  local reward=$1 snap row valid gaps results="" best pick floor
  mkdir -p "$tmp/$reward"
  for snap in "$work/$reward.ckpt".step*; do
    case $snap in *.val*) continue ;; esac
    [ -f "$snap" ] || { echo "$0: no snapshot of the $reward model in $work" >&2; return 1; }
    if [ ! -s "$snap.val$queries" ] || [ "$snap.val$queries" -ot "$snap" ] || [ "$snap.val$queries" -ot "$ddp" ]; then
      cp "$snap" "$tmp/$reward/$reward.ckpt"
      row=$("$ddp" eval --scene "$scene" --models "$tmp/$reward" --strategies cfg-$reward --queries "$queries" \
              --query-seed 1000 --quiet | grep "^| cfg")
      valid=$(echo "$row" | awk -F'|' '{split($3, a, "/"); print a[1] + 0}')
      gaps=$(echo "$row" | awk -F'|' '{printf "%.4f", $8 + $9}')
      echo "$valid $gaps" > "$snap.val$queries"
    fi
    read -r valid gaps < "$snap.val$queries"
    echo "  $reward ${snap##*.}: $valid/$queries valid, goal + start gap $gaps m"
    results+="$snap $valid $gaps"$'\n'
  done
  best=$(printf '%s' "$results" | awk -v n="$queries" '
    { snap[NR] = $1; valid[NR] = $2; gaps[NR] = $3; if ($2 > top) top = $2 }
    END {
      floor = top - 2 * n / 100
      for (i = 1; i <= NR; ++i) if (valid[i] >= floor && (pick == 0 || gaps[i] < gaps[pick])) pick = i
      printf "%s %.1f", snap[pick], floor
    }')
  pick=${best% *} floor=${best#* }
  cp "$pick" "$out/$reward.ckpt"
  echo "  $reward: ${pick##*.} -> $out/$reward.ckpt (the smallest gaps of those with at least $floor of $queries valid)"
}
validate dense &
validate sparse &
fail=0
for job in $(jobs -p); do wait "$job" || fail=1; done
[ $fail -eq 0 ] || { echo "$0: a validation failed" >&2; exit 1; }
echo "== done in $(( ($(date +%s) - start) / 60 )) min: $out/dense.ckpt, $out/sparse.ckpt"
