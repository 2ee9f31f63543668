#!/usr/bin/env bash
# A/B of the augmentation's fill and the attention's frame (docs/learning.md "The corner
# picks of one demonstration") on the cell the paper table found wanting: remove-obstacle,
# 1 demonstration (the paper table's first, base seed 0), paper profile (320 x 240,
# ResNet43_8s, 1,000 iterations), 100 test episodes (eval seed 0: the table's test seeds).
# Usage: results/ab-fill/run.sh INKCTL NAME SEED [inkctl train options...]
#   e.g. run.sh inkctl-82f2229 black 1 --augment-fill black;  run.sh inkctl-9e60497 frame 0
# Writes results/ab-fill/NAME_sSEED.json (evaluation), NAME_sSEED_loss.csv, log.txt. Demos and
# checkpoints go to ${AB_WORK:-/work/ab/fill-work} (not committed). Resumable.
set -euo pipefail
inkctl="$1"; name="$2"; s="$3"; shift 3
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="${AB_WORK:-/work/ab/fill-work}"; mkdir -p "$work"
export OMP_WAIT_POLICY=PASSIVE
log() { echo "$(date -u +%FT%TZ) $*" >> "$here/log.txt"; }
ev="$here/${name}_s$s.json"
[ -f "$ev" ] && exit 0
[ -d "$work/demos/remove-obstacle" ] ||
  "$inkctl" demos --task remove-obstacle --n 1 --seed 0 --out "$work/demos" > "$work/demos.txt" 2>&1
run="$work/runs/${name}_s$s"; resume=(); [ -f "$run/checkpoint.inkckpt" ] && resume=(--resume)
log "start $name seed $s: $inkctl ($("$inkctl" --version 2>&1 | head -1)), train options: $*"
t0=$(date +%s)
nice -n 10 "$inkctl" train --data "$work/demos/remove-obstacle" --out "$run" --profile paper \
  --seed "$s" --threads 2 "$@" "${resume[@]}" > "$work/train_${name}_s$s.txt" 2>&1
t1=$(date +%s)
cp "$run/loss.csv" "$here/${name}_s${s}_loss.csv"
nice -n 10 "$inkctl" eval --task remove-obstacle --checkpoint "$run/checkpoint.inkckpt" \
  --episodes 100 --seed 0 --out "$ev.tmp" > "$work/eval_${name}_s$s.txt" 2>&1
mv "$ev.tmp" "$ev"
t2=$(date +%s)
log "$name seed $s: train $((t1 - t0)) s, eval $((t2 - t1)) s, load $(cut -d' ' -f1-3 /proc/loadavg): $(tail -1 "$work/eval_${name}_s$s.txt")"
