#!/usr/bin/env bash
# Sweeps the classifier-free guidance weight w over the shipped models on crossing queries of
# the validation seed 1000 (reports use seed 1): one `ddp eval` table per scene and w.
#   sweep_guidance.sh [QUERIES] [W_LIST] [STRATEGIES] [extra ddp eval flags...]
set -euo pipefail
queries=${1:-20} weights=${2:-1.2,3,5,8,12,15,20} strategies=${3:-cfg-dense+cg}
shift $(( $# < 3 ? $# : 3 ))
root=$(cd "$(dirname "$0")/.." && pwd)
ddp=${DDP:-$root/build/ddp}
for scene in scn1 scn2; do
  for w in ${weights//,/ }; do
    echo "## $scene, w = $w"
    OPENBLAS_NUM_THREADS=1 "$ddp" eval --scene "$root/config/scenes/$scene.yaml" --models "$root/models/$scene" \
        --strategies "$strategies" --queries "$queries" --query-seed 1000 --guidance-scale "$w" --threads 1 --quiet "$@"
    echo
  done
done
