#!/usr/bin/env bash
# One configuration of the fixed A/B protocol of docs/learning.md ("What the parity fixes do"):
# draw-above-circuit and all-in-one, 10 oracle demonstrations (base seed 0), quick profile,
# 2,000 iterations, training seeds 0 and 1, 50 test episodes (eval seed 0: test seeds 1, 3, ..).
# Usage: results/ab-quick/run_ab.sh NAME INKCTL [extra train options...]
# Writes results/ab-quick/NAME/: eval_<task>_s<seed>.json, loss_<task>_s<seed>.csv, log.txt.
# Demonstrations, checkpoints and the scratch runs go to ${AB_WORK:-/tmp/ab-work}/NAME (not
# committed: regenerated from the seeds). Resumable: finished evaluations are skipped.
set -euo pipefail
name="$1"; inkctl="$2"; shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$here/$name"; work="${AB_WORK:-/tmp/ab-work}/$name"
mkdir -p "$out" "$work"
export OMP_WAIT_POLICY=PASSIVE
log() { echo "$(date -u +%FT%TZ) $*" >> "$out/log.txt"; }
log "config $name: inkctl $inkctl, extra train options: $*"
for task in draw-above-circuit all-in-one; do
  "$inkctl" demos --task "$task" --n 10 --seed 0 --out "$work/demos" > "$work/demos_$task.txt" 2>&1
  log "demos $task: $(tail -1 "$work/demos_$task.txt")"
  for s in 0 1; do
    ev="$out/eval_${task}_s$s.json"
    [ -f "$ev" ] && continue
    run="$work/runs/${task}_s$s"
    resume=(); [ -f "$run/checkpoint.inkckpt" ] && resume=(--resume)
    t0=$(date +%s)
    "$inkctl" train --data "$work/demos/$task" --out "$run" --profile quick --iters 2000 \
      --seed "$s" "${resume[@]}" "$@" > "$work/train_${task}_s$s.txt" 2>&1
    t1=$(date +%s)
    cp "$run/loss.csv" "$out/loss_${task}_s$s.csv"
    "$inkctl" eval --task "$task" --checkpoint "$run/checkpoint.inkckpt" --episodes 50 --seed 0 \
      --out "$ev.tmp" > "$work/eval_${task}_s$s.txt" 2>&1
    mv "$ev.tmp" "$ev"
    t2=$(date +%s)
    log "$task seed $s: train $((t1 - t0)) s, eval $((t2 - t1)) s, load $(cut -d' ' -f1-3 /proc/loadavg): $(tail -1 "$work/eval_${task}_s$s.txt")"
  done
done
log "config $name done"
