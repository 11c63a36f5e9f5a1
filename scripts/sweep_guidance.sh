#!/usr/bin/env bash
# Chooses the classifier-free guidance weight w by validation: evaluates the shipped models of
# each scene at every w on crossing queries drawn with the validation seed 1000 (not the seed 1
# of the reported evaluation) and prints one table row per scene, strategy and w.
#   sweep_guidance.sh [QUERIES] [W_LIST] [STRATEGIES] [extra ddp eval flags...]
set -euo pipefail
queries=${1:-20} weights=${2:-1.2,3,5,8,12,15,20} strategies=${3:-cfg-dense+cg}
shift $(( $# < 3 ? $# : 3 ))
root=$(cd "$(dirname "$0")/.." && pwd)
ddp=${DDP:-$root/build/ddp}
echo "| scene | w | strategy | valid | any of n valid | mean min clearance (m) | mean goal gap (m) | max goal gap (m) | mean goal gap before re-timing (m) | mean length (m) | median time (ms) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for scene in scn1 scn2; do
  for w in ${weights//,/ }; do
    OPENBLAS_NUM_THREADS=1 "$ddp" eval --scene "$root/config/scenes/$scene.yaml" --models "$root/models/$scene" \
        --strategies "$strategies" --queries "$queries" --query-seed 1000 --guidance-scale "$w" --threads 1 --quiet "$@" |
      grep '^| cfg' | sed "s/^| /| $scene | $w | /"
  done
done
