#!/usr/bin/env bash
# How much an n = 1 cell depends on WHICH one demonstration it learns from (issue 16). The table's
# n = 1 cell learns from the task's first demonstration (train seed 0); here the same paper-profile
# training (the table's binary, 1,000 iterations, training seed 0) learns from another single
# demonstration, `inkctl demos --n 1 --seed D` (train seed 2 D, or the next accepted one), and is
# evaluated on the table's 100 test episodes (seed 0). Only the demonstration differs from the
# table's cell. One long job at a time; resumable (finished draws are skipped, an interrupted
# training resumes from its checkpoint).
#   results/paper-table/draws.sh COMMIT TASK D1 [D2 ...]     (COMMIT: the table's)
# Writes draws/cells/TASK_n1_dD.json (the eval report with every step, the demonstration's
# demos.json, the table's commit and this command), draws/runs/*/loss.csv,
# draws/run.log; commit them with results/paper-table/commit_cells.sh.
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: draws.sh COMMIT TASK D1 [D2 ...]}")"
task="${2:?usage: draws.sh COMMIT TASK D1 [D2 ...]}"
shift 2
[ $# -gt 0 ] || { echo "draws: name at least one demonstration seed D" >&2; exit 2; }
source "$(dirname "${BASH_SOURCE[0]}")/table_binary.sh"
out="$table/draws"
mkdir -p "$out/cells" "$out/runs" "$out/demos"
log="$out/run.log"
export OMP_WAIT_POLICY=PASSIVE
echo "$(date -u +%FT%TZ) start: commit $commit, binary $bin, $task, demonstration seeds $*" >>"$log"
for d in "$@"; do
  name="${task}_n1_d$d"
  cell="$out/cells/$name.json"
  [ -f "$cell" ] && continue
  demos="$out/demos/d$d"
  nice -n 10 "$bin" demos --task "$task" --n 1 --seed "$d" --out "$demos" >>"$log" 2>&1
  run="$out/runs/$name"
  resume=()
  [ -f "$run/checkpoint.inkckpt" ] && resume=(--resume)
  echo "$(date -u +%FT%TZ) $name: training" >>"$log"
  nice -n 10 "$bin" train --data "$demos/$task" --demos 1 --profile paper --seed 0 --out "$run" \
    "${resume[@]}" >>"$log" 2>&1
  echo "$(date -u +%FT%TZ) $name: evaluating" >>"$log"
  nice -n 10 "$bin" eval --task "$task" --checkpoint "$run" --episodes 100 --seed 0 \
    --out "$cell.tmp" >>"$log" 2>&1
  # The cell names what made it: the demonstration (demos.json: accepted seed), binary, command.
  python3 - "$cell.tmp" "$demos/$task/demos.json" "$commit" "$task" "$d" <<'PY'
import json, sys
cell, demos, commit, task, d = sys.argv[1:]
j = json.load(open(cell))
j["demonstrations"] = json.load(open(demos))
j["table_commit"] = commit
j["command"] = f"results/paper-table/draws.sh {commit} {task} {d}"
json.dump(j, open(cell, "w"), indent=2)
open(cell, "a").write("\n")
PY
  mv "$cell.tmp" "$cell"
  echo "$(date -u +%FT%TZ) $name: done" >>"$log"
done
echo "$(date -u +%FT%TZ) end" >>"$log"
