#!/usr/bin/env bash
# Two cells of this table fell below their 400-iteration values (../quick-table-v2, the same runs
# trained on): bridge-forbidden-zones n10 0.942 -> 0.677, all-in-one n1 0.826 -> 0.596. Is that
# the 1,000 iterations or the one training seed? The same cell trained with seeds 1 and 2 (the
# table's binary, demonstrations and 50 test episodes, seed 0), each evaluated at 400 (snapshot)
# and 1,000 iterations.
#   INK_TABLE_WORKTREE=DIR results/quick-table-v3/seeds.sh TASK N   (default ../quick-3697a77)
# Writes seeds/<task>_n<N>_s<S>_it<I>.json and the runs' loss logs; resumable (finished files skipped).
set -euo pipefail
root="$(git rev-parse --show-toplevel)"
here="$root/results/quick-table-v3"
wt="${INK_TABLE_WORKTREE:-$root/../quick-3697a77}"
[ "$(git -C "$wt" rev-parse --short HEAD)" = 3697a77 ] || { echo "seeds.sh: $wt is not at 3697a77" >&2; exit 2; }
bin="$wt/build/app/inkctl/inkctl"
task="${1:?usage: seeds.sh TASK N}"
n="${2:?usage: seeds.sh TASK N}"
log="$here/seeds/run.log"
mkdir -p "$here/seeds"
export OMP_WAIT_POLICY=PASSIVE
echo "$(date -u +%FT%TZ) start: commit 3697a77, binary $bin" >>"$log"
for s in ${INK_SEEDS:-1 2}; do
  run="$here/runs/${task}_n${n}_s$s"
  if [ ! -f "$here/seeds/${task}_n${n}_s${s}_loss.csv" ]; then   # copied once training finished
    resume=(); [ -f "$run/checkpoint.inkckpt" ] && resume=(--resume)
    nice -n 10 "$bin" train --data "$here/demos/$task" --demos "$n" --profile quick --seed "$s" \
      --snapshots 400 --out "$run" "${resume[@]}" >>"$log" 2>&1
    cp "$run/loss.csv" "$here/seeds/${task}_n${n}_s${s}_loss.csv"
  fi
  for it in 400 1000; do
    res="$here/seeds/${task}_n${n}_s${s}_it$it.json"
    [ -f "$res" ] && continue
    ck="$run/snapshot_$it.inkckpt"; [ "$it" = 1000 ] && ck="$run/checkpoint.inkckpt"
    echo "$(date -u +%FT%TZ) $task n$n seed $s: evaluating iteration $it" >>"$log"
    nice -n 10 "$bin" eval --task "$task" --checkpoint "$ck" --episodes 50 --seed 0 \
      --out "$res.part" >>"$log" 2>&1
    mv "$res.part" "$res"
  done
done
echo "$(date -u +%FT%TZ) end" >>"$log"
