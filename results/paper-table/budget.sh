#!/usr/bin/env bash
# Beyond the paper (issue 16): what the paper's 1,000 iterations leave on the table. The n = 100
# paper-profile runs of all-in-one, draw-above-circuit and bridge-forbidden-zones, once their
# table cells are finished, are copied and continued to 5,000 iterations (snapshots at 2,000
# and 5,000; the table's own checkpoint is the 1,000 one), each snapshot evaluated on the
# table's 100 test episodes (seed 0). Made by the table's binary (the same commit and worktree
# as run.sh), after the table: one long job at a time. Resumable: finished evaluations are
# skipped, an interrupted continuation resumes from its checkpoint.
#   results/paper-table/budget.sh COMMIT     (the commit the table was made on)
# Then commit with results/paper-table/commit_cells.sh and draw the plot:
#   python3 results/paper-table/plot_budget.py   -> docs/budget.png
# For a smoke test of this script (not results): INK_BUDGET_OUT=/tmp/b INK_BUDGET_TASKS=remove-obstacles
# INK_BUDGET_ITERS="1010 1020" INK_BUDGET_EPISODES=2 results/paper-table/budget.sh COMMIT
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: budget.sh COMMIT}")"
source "$(dirname "${BASH_SOURCE[0]}")/table_binary.sh"
out="${INK_BUDGET_OUT:-$table/budget}"
iters=(${INK_BUDGET_ITERS:-2000 5000})   # the continuation's snapshots; the last is where it stops
last="${iters[${#iters[@]}-1]}"
episodes="${INK_BUDGET_EPISODES:-100}"
mkdir -p "$out/runs" "$out/cells"
log="$out/run.log"
export OMP_WAIT_POLICY=PASSIVE
echo "$(date -u +%FT%TZ) start: commit $commit, binary $bin" >>"$log"
for task in ${INK_BUDGET_TASKS:-all-in-one draw-above-circuit bridge-forbidden-zones}; do
  cell="$table/cells/${task}_n100.json"
  if [ ! -f "$cell" ]; then
    echo "$(date -u +%FT%TZ) $task: the table's n = 100 cell is not finished yet, skipped" >>"$log"
    continue
  fi
  run="$out/runs/${task}_n100"
  src="$table/runs/${task}_n100"
  if [ ! -f "$run/snapshot_1000.inkckpt" ] && [ ! -f "$src/checkpoint.inkckpt" ]; then
    # A new machine: checkpoints and the n = 100 demonstrations are not committed. The table's
    # own commands (same binary, seeds and demonstrations) retrain its run from iteration 0; its
    # losses, compared with the committed loss log, say whether it is the table's run again.
    echo "$(date -u +%FT%TZ) $task: the table's checkpoint is not here: retraining its run" >>"$log"
    resume=()
    if [ -f "$run/checkpoint.inkckpt" ]; then resume=(--resume); else rm -rf "$run"; fi
    nice -n 10 "$bin" demos --task "$task" --n 100 --seed 0 --out "$table/demos" >>"$log" 2>&1
    nice -n 10 "$bin" train --data "$table/demos/$task" --demos 100 --profile paper --seed 0 \
      --out "$run" "${resume[@]}" >>"$log" 2>&1
    if cmp -s <(cut -d, -f1-3 "$run/loss.csv") <(cut -d, -f1-3 "$src/loss.csv"); then
      echo "$(date -u +%FT%TZ) $task: the retrained run's 1,000 losses are the table's: the same run" >>"$log"
    else
      # Another run: the points of the lost one (evaluated earlier) are not its points.
      echo "$(date -u +%FT%TZ) $task: the retrained run's losses DIFFER from the table's:" \
        "its earlier budget cells are removed and evaluated again" >>"$log"
      rm -f "$out/cells/${task}_n100_it"*.json
    fi
    cp "$run/checkpoint.inkckpt" "$run/snapshot_1000.inkckpt"
  fi
  if [ ! -f "$run/snapshot_1000.inkckpt" ]; then
    # The table's finished run, before anything extends it: its checkpoint is iteration 1,000.
    mkdir -p "$run"
    cp "$table/runs/${task}_n100/checkpoint.inkckpt" "$run/checkpoint.inkckpt"
    cp "$table/runs/${task}_n100/loss.csv" "$run/loss.csv"
    cp "$run/checkpoint.inkckpt" "$run/snapshot_1000.inkckpt"
  fi
  if [ ! -f "$run/snapshot_$last.inkckpt" ]; then
    echo "$(date -u +%FT%TZ) $task: continuing to $last iterations" >>"$log"
    nice -n 10 "$bin" train --data "$table/demos/$task" --demos 100 --profile paper --seed 0 \
      --out "$run" --resume --extend-to "$last" --snapshots "$(IFS=,; echo "${iters[*]}")" \
      >>"$log" 2>&1
  fi
  for it in 1000 "${iters[@]}"; do
    res="$out/cells/${task}_n100_it${it}.json"
    [ -f "$res" ] && continue
    echo "$(date -u +%FT%TZ) $task: evaluating iteration $it" >>"$log"
    nice -n 10 "$bin" eval --task "$task" --checkpoint "$run/snapshot_$it.inkckpt" \
      --episodes "$episodes" --seed 0 --out "$res.part" >>"$log" 2>&1
    mv "$res.part" "$res"
  done
  # The 1,000-iteration evaluation is the table's cell again: the same episodes, the same result.
  python3 - "$cell" "$out/cells/${task}_n100_it1000.json" <<'EOF' >>"$log"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
if a["episodes"] == b["episodes"]:
    same = abs(a["mean_reward"] - b["mean_reward"]) < 1e-9
    print(f"{sys.argv[2]}: {b['mean_reward']:.6f}, the table's cell {a['mean_reward']:.6f}: "
          + ("the same" if same else "DIFFERENT: not the table's episodes or policy"))
EOF
done
# The paper's own real-world layout (issue 16's goal: both circuits drawn, reward >= 0.9), by the
# table's all-in-one n = 100 policy (1,000 iterations), 10 episodes of that one scene.
real="$out/real-world-all-in-one_n100.json"
if [ -f "$table/cells/all-in-one_n100.json" ] && [ ! -f "$real" ]; then
  echo "$(date -u +%FT%TZ) real-world-all-in-one: the all-in-one n = 100 policy" >>"$log"
  nice -n 10 "$bin" eval --scene "$root/scenes/real-world-all-in-one.json" \
    --checkpoint "$table/runs/all-in-one_n100" --episodes 10 --seed 0 --out "$real.part" \
    >>"$log" 2>&1
  mv "$real.part" "$real"
fi
echo "$(date -u +%FT%TZ) end" >>"$log"
