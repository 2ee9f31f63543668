#!/usr/bin/env bash
# Commits the finished cells of a quick table made by run.sh (cell JSON, each finished run's loss
# log, table.md/csv, run.log; never checkpoints or demonstrations), one commit naming the new cells.
#   results/quick-table-v2/commit_cells.sh [DIR]     (DIR: the table folder, default this one)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$(realpath "${1:-$here}")"
# table.md/csv from the cells finished so far, by the table's own binary (run.log's last start).
bin="$(sed -n 's/.*start: commit [0-9a-f]*, binary \(.*\)$/\1/p' run.log | tail -1)"
[ -x "$bin" ] && "$bin" table --profile quick --seed 0 --out . --write-only >/dev/null
for f in .gitignore cells/*.json table.md table.csv run.log; do
  [ -e "$f" ] && git add "$f"
done
# A run's loss log once its cell is finished (a run still training is not committed half-way).
for f in runs/*/loss.csv; do
  [ -e "$f" ] && [ -e "cells/$(basename "$(dirname "$f")").json" ] && git add "$f"
done
new="$(git diff --cached --name-only -- cells | xargs -r -n1 basename | sed 's/\.json$//' | tr '\n' ' ')"
[ -n "$new" ] || { echo "no new cells"; exit 0; }
commit="$(sed -n 's/.*start: commit \([0-9a-f]*\).*/\1/p' run.log | tail -1)"
git commit -qm "Quick table $(basename "$PWD"): cells $new(results/quick-table-v2/run.sh on commit $commit)"
echo "committed: $new"
