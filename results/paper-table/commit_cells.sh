#!/usr/bin/env bash
# Commits the finished cells of the paper table (cell JSON, each run's loss log, table.md/csv,
# run.log; never checkpoints or demonstrations), one commit naming the new cells.
#   results/paper-table/commit_cells.sh [DIR PROFILE]
# DIR PROFILE: another table folder and its profile, e.g. results/quick-table-v3 quick.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$(realpath "${1:-$here}")"
profile="${2:-paper}"
# table.md/csv from the cells finished so far, by the table's own binary (the last run.log start
# line names it): while the table runs they show its progress here and in the Training dock.
bin="$(sed -n 's/.*start: commit [0-9a-f]*, binary \(.*\)$/\1/p' run.log | tail -1)"
if [ -x "$bin" ]; then
  "$bin" table --profile "$profile" --seed 0 --out . --write-only >/dev/null
fi
# Each existing path on its own: one missing pattern (no finished run yet) must not stop the rest.
for f in .gitignore cells/*.json table.md table.csv run.log budget/cells/*.json budget/*.json budget/run.log \
  draws/cells/*.json draws/run.log; do
  [ -e "$f" ] && git add "$f"
done
# A run's loss log once its cell is finished (a run still training is not committed half-way).
for f in runs/*/loss.csv; do
  [ -e "$f" ] && [ -e "cells/$(basename "$(dirname "$f")").json" ] && git add "$f"
done
# budget.sh's continued runs: the loss log once the last snapshot is evaluated.
for f in budget/runs/*/loss.csv; do
  r="$(basename "$(dirname "$f")")"
  [ -e "$f" ] && [ -e "budget/cells/${r}_it5000.json" ] && git add "$f"
done
# draws.sh's single-demonstration runs: the loss log once the draw is evaluated.
for f in draws/runs/*/loss.csv; do
  [ -e "$f" ] && [ -e "draws/cells/$(basename "$(dirname "$f")").json" ] && git add "$f"
done
new="$(git diff --cached --name-only -- cells budget/cells budget/*.json draws/cells | xargs -r -n1 basename | sed 's/\.json$//' | tr '\n' ' ')"
[ -n "$new" ] || { echo "no new cells"; exit 0; }
git commit -qm "$(basename "$PWD"): cells $new(run.sh on commit $(sed -n 's/.*start: commit \([0-9a-f]*\).*/\1/p' run.log | tail -1))"
echo "committed: $new"
