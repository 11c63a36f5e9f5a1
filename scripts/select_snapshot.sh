#!/usr/bin/env bash
# Chooses the training length of a model by validation: evaluates every snapshot
# (OUT.stepNNNNNN written by `ddp train --snapshot-every`) on crossing queries drawn with a
# validation seed (not the seed of the reported evaluation) and prints one line per snapshot.
#   select_snapshot.sh SCENE.yaml MODEL.ckpt [STRATEGY] [QUERIES] [extra ddp eval flags...]
set -euo pipefail
scene=$1 model=$2 strategy=${3:-cfg-dense} queries=${4:-100}
shift $(( $# < 4 ? $# : 4 ))
ddp=${DDP:-$(cd "$(dirname "$0")/.." && pwd)/build/ddp}
reward=dense
case "$strategy" in *sparse*) reward=sparse ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for snap in "$model".step*; do
  cp "$snap" "$tmp/$reward.ckpt"
  row=$(OPENBLAS_NUM_THREADS=1 "$ddp" eval --scene "$scene" --models "$tmp" --strategies "$strategy" --queries "$queries" \
          --query-seed 1000 --quiet "$@" | tail -1)
  echo "${snap##*.} $row"
done
