#!/usr/bin/env bash
# One small learning cell end to end (not a table cell: 100 instead of the quick profile's 400
# iterations, 10 test episodes): 1 oracle demonstration of remove-obstacle, quick-profile
# networks, training, evaluation against the oracle and a random policy, heatmaps of one
# test scene. Usage: results/run_small_cell.sh BUILD_DIR OUT_DIR
set -euo pipefail
build="${1:-build}"; out="${2:-results/small-cell-remove-obstacle}"
inkctl="$build/app/inkctl/inkctl"
export OMP_WAIT_POLICY=PASSIVE
mkdir -p "$out"
{
  echo "commit $(git rev-parse HEAD)"; echo "date $(date -u +%FT%TZ)"; echo "host $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
  set -x
  "$inkctl" demos --task remove-obstacle --n 1 --seed 0 --out "$out/demos"
  time "$inkctl" train --data "$out/demos/remove-obstacle" --demos 1 --iters 100 --profile quick --seed 0 --checkpoint-every 50 --out "$out/run"
  time "$inkctl" eval --task remove-obstacle --checkpoint "$out/run/checkpoint.inkckpt" --episodes 10 --seed 0 --out "$out/eval_policy.json"
  "$inkctl" eval --task remove-obstacle --agent oracle --episodes 10 --seed 0 --out "$out/eval_oracle.json"
  "$inkctl" eval --task remove-obstacle --agent random --episodes 10 --seed 0 --out "$out/eval_random.json"
  "$inkctl" infer --checkpoint "$out/run/checkpoint.inkckpt" --demo "$out/demos/remove-obstacle/episode_0.inkdemo" --png "$out/heatmaps_demo.png" --actions "$out/action_demo.json"
} > "$out/log.txt" 2>&1
