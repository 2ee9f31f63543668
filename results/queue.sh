#!/usr/bin/env bash
# Issue 16's long jobs, one at a time, in the issue's order, all by ONE commit's binary (the
# worktree results/paper-table/run.sh builds): the paper table, then the paper budget's
# continuation of its n = 100 runs, then the quick table redone after the parity fixes.
# Each step is resumable and skips what is finished, so after an interruption rerun this.
#   (setsid nohup nice -n 10 results/queue.sh COMMIT >/dev/null 2>&1 &)
# Commit as cells finish: results/paper-table/commit_cells.sh (paper table and budget); the
# quick table's cells/, table.md, table.csv, run.log and finished runs' loss.csv by hand.
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: queue.sh COMMIT}")"
root="$(git rev-parse --show-toplevel)"
"$root/results/paper-table/run.sh" "$commit"      # exit 1 while the table is unfinished
"$root/results/paper-table/budget.sh" "$commit"
wt="${INK_TABLE_WORKTREE:-$root/../table-$commit}"
out="$root/results/quick-table-v2"
mkdir -p "$out"
echo "$(date -u +%FT%TZ) start: commit $commit, binary $wt/build/app/inkctl/inkctl" >>"$out/run.log"
OMP_WAIT_POLICY=PASSIVE nice -n 10 "$wt/build/app/inkctl/inkctl" table --profile quick --seed 0 \
  --out "$out" >>"$out/run.log" 2>&1
echo "$(date -u +%FT%TZ) end" >>"$out/run.log"
