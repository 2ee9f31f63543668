#!/usr/bin/env bash
# Issue 16's paper-profile long jobs, one at a time, in the issue's order, all by ONE commit's
# binary (the worktree results/paper-table/run.sh builds): the paper table, then the paper
# budget's continuation of its n = 100 runs. Each step is resumable and skips what is finished,
# so after an interruption (or on a new machine) rerun this.
#   (setsid nohup nice -n 10 results/queue.sh COMMIT >/dev/null 2>&1 &)
# Commit as cells finish: results/paper-table/commit_cells.sh. The quick table redone after the
# parity fixes has its own script and commit: results/quick-table-v2/run.sh.
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: queue.sh COMMIT}")"
root="$(git rev-parse --show-toplevel)"
"$root/results/paper-table/run.sh" "$commit"      # exit 1 while the table is unfinished
"$root/results/paper-table/budget.sh" "$commit"
