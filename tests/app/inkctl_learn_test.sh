#!/usr/bin/env bash
# inkctl demos / train / infer / eval / table end to end on tiny runs (quick profile, a few
# iterations): exit codes, files written, error messages naming the file.
# usage: inkctl_learn_test.sh INKCTL SOURCE_DIR
inkctl="$1"
SRC="$2"
. "$(dirname "$0")/cli_test_lib.sh"
export OMP_WAIT_POLICY=PASSIVE

"$inkctl" demos >/dev/null 2>&1; check "demos without arguments" 2 $?
"$inkctl" demos --help >"$tmp/h" 2>&1; check "demos --help" 0 $?
contains "demos --help names the threshold" "$tmp/h" "--threshold"
"$inkctl" demos --task nope --n 1 --out "$tmp/d" >/dev/null 2>&1; check "unknown task" 2 $?
"$inkctl" demos --task remove-obstacle --n 1 --out "$tmp/d" >"$tmp/o" 2>&1; check "demos" 0 $?
contains "demos report" "$tmp/o" "1 accepted"
[ -f "$tmp/d/remove-obstacle/episode_0.inkdemo" ]; check "episode file" 0 $?

"$inkctl" train --data "$tmp/d/remove-obstacle" --out "$tmp/r" --profile quick --iters 2 \
  --checkpoint-every 1 >"$tmp/o" 2>&1; check "train" 0 $?
[ -f "$tmp/r/checkpoint.inkckpt" ] && [ -f "$tmp/r/loss.csv" ]; check "checkpoint and loss log" 0 $?
contains "loss log header" "$tmp/r/loss.csv" "iteration,attention_loss,transport_loss,seconds"
"$inkctl" train --data "$tmp/d/remove-obstacle" --out "$tmp/r" --profile quick --iters 2 \
  >/dev/null 2>&1; check "train refuses to overwrite a run" 2 $?
"$inkctl" train --data "$tmp/d/remove-obstacle" --out "$tmp/r" --profile paper --resume \
  >"$tmp/o" 2>&1; check "train --resume refuses another profile" 3 $?
contains "the clash is named" "$tmp/o" "the run was started with profile quick, not paper"
"$inkctl" train --data "$tmp/d/remove-obstacle" --out "$tmp/r" --resume >"$tmp/o" 2>&1
check "train --resume of a finished run" 0 $?
contains "resume shows the run's own profile" "$tmp/o" "quick profile, from iteration 2"

# --data takes the demos --out folder when it holds one task; settings land in the checkpoint.
"$inkctl" train --data "$tmp/d" --out "$tmp/r3" --profile quick --iters 1 --augment uniform \
  --augment-fill black --init torch --labels raw >"$tmp/o" 2>"$tmp/e"; check "train --data on the demos folder" 0 $?
contains "the task folder is used" "$tmp/o" "training on 1 demonstrations of $tmp/d/remove-obstacle"
[ "$(grep -c $'\r' "$tmp/e")" = 0 ]; check "progress to a file has no carriage returns" 0 $?
contains "progress to a file ends in a line" "$tmp/e" "100% iteration 1/1"
grep -aq '"augmentation":{"fill":"black","kind":"uniform"' "$tmp/r3/checkpoint.inkckpt"; check "augmentation recorded" 0 $?
grep -aq '"init":"torch"' "$tmp/r3/checkpoint.inkckpt"; check "init recorded" 0 $?
grep -aq '"labels":"raw"' "$tmp/r3/checkpoint.inkckpt"; check "labels recorded" 0 $?
"$inkctl" train --data "$tmp/d" --out "$tmp/r3" --resume --init glorot >"$tmp/o" 2>&1
check "resume refuses another --init" 3 $?
contains "the --init clash is named" "$tmp/o" "the run was started with --init torch, not glorot"
"$inkctl" train --data "$tmp/d" --out "$tmp/r3" --resume --augment-fill median >"$tmp/o" 2>&1
check "resume refuses another --augment-fill" 3 $?
contains "the fill clash is named" "$tmp/o" "the run was started with --augment-fill black, not median"
"$inkctl" train --data "$tmp/d" --out "$tmp/r5" --profile quick --iters 2 --snapshots 1 >"$tmp/o" 2>&1
check "train --snapshots" 0 $?
[ -f "$tmp/r5/snapshot_1.inkckpt" ]; check "snapshot at iteration 1" 0 $?
"$inkctl" train --data "$tmp/d" --out "$tmp/r5" --resume --extend-to 3 >"$tmp/o" 2>&1
check "train --resume --extend-to" 0 $?
contains "extended run goes on" "$tmp/o" "iteration 3: attention loss"
"$inkctl" train --data "$tmp/d" --out "$tmp/r5" --resume --extend-to 2 >"$tmp/o" 2>&1
check "extend below the run's iteration" 3 $?
contains "extend clash named" "$tmp/o" "the run is at iteration 3, beyond --extend-to 2"
"$inkctl" train --data "$tmp/d" --out "$tmp/r4" --iters 20000000 >"$tmp/o" 2>&1
check "train --iters beyond the declared maximum" 2 $?
contains "the range is core's" "$tmp/o" "--iters: expected a whole number in 0..10000000: 20000000"
"$inkctl" train --data "$tmp/d" --out "$tmp/r4" --augment sideways >"$tmp/o" 2>&1
check "train --augment bad value" 2 $?
contains "bad --augment message" "$tmp/o" "inkctl train: --augment: expected one of ravens, uniform, none: sideways"
mkdir -p "$tmp/d2/a" "$tmp/d2/b" && cp "$tmp/d/remove-obstacle/episode_0.inkdemo" "$tmp/d2/a/" \
  && cp "$tmp/d/remove-obstacle/episode_0.inkdemo" "$tmp/d2/b/"
"$inkctl" train --data "$tmp/d2" --out "$tmp/r4" >"$tmp/o" 2>&1; check "train --data with two tasks" 3 $?
contains "the tasks are named" "$tmp/o" "holds demonstrations of several tasks (a, b): name one folder"

"$inkctl" infer --checkpoint "$tmp/r" --demo "$tmp/d/remove-obstacle/episode_0.inkdemo" \
  --png "$tmp/h2.png" >"$tmp/o" 2>&1; check "infer --checkpoint RUN_DIR" 0 $?
"$inkctl" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/s" >/dev/null 2>&1
"$inkctl" infer --checkpoint "$tmp/r" --capture "$tmp/s/step_00/cameras" --png "$tmp/h3.png" \
  >"$tmp/o" 2>&1; check "infer --capture (a capture folder)" 0 $?
[ -s "$tmp/h3.png" ]; check "capture heatmap png" 0 $?
contains "capture action" "$tmp/o" '"place_bin"'
"$inkctl" infer --checkpoint "$tmp/r" --capture "$tmp/nope" --png "$tmp/h4.png" >"$tmp/o" 2>&1
check "infer --capture of a missing folder" 3 $?
"$inkctl" infer --checkpoint "$tmp/r/checkpoint.inkckpt" --demo "$tmp/d/remove-obstacle/episode_0.inkdemo" \
  --png "$tmp/h.png" --actions "$tmp/a.json" >"$tmp/o" 2>&1; check "infer" 0 $?
[ -s "$tmp/h.png" ]; check "heatmap png" 0 $?
contains "action in the sim format" "$tmp/a.json" "\"place\""

"$inkctl" eval --task remove-obstacle --agent oracle --episodes 2 --out "$tmp/e.json" >"$tmp/o" 2>&1
check "eval oracle" 0 $?
contains "eval summary" "$tmp/o" "mean reward"
contains "eval success rate" "$tmp/o" "success rate 100%"
contains "eval JSON step log" "$tmp/e.json" '"step_log"'
"$inkctl" eval --task remove-obstacle --agent oracle --episodes 1 --json >"$tmp/ej.json" 2>"$tmp/e2"
check "eval --json" 0 $?
python3 - "$tmp/ej.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["task"] == "remove-obstacle" and d["agent"] == "oracle" and d["episodes"] == 1, d
assert d["success_rate"] == 1 and len(d["per_episode"][0]["step_log"]) >= 1, d
print("ok: eval --json")
PY
contains "eval shows progress" "$tmp/e2" "100% "
"$inkctl" -q eval --task=remove-obstacle --agent=oracle --episodes=1 >"$tmp/o" 2>"$tmp/e3"; check "eval -q" 0 $?
[ ! -s "$tmp/e3" ]; check "-q silences the progress lines" 0 $?
contains "-q keeps the result" "$tmp/o" "success rate 100%"
"$inkctl" demos --task remove-obstacle --n 1 --out "$tmp/d" --json -q >"$tmp/dj.json" 2>"$tmp/e4"
check "demos --json (resumed)" 0 $?
python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["accepted"] == 1 and d["accepted_seeds"] == [0], d' "$tmp/dj.json"
check "demos --json report" 0 $?
[ ! -s "$tmp/e4" ]; check "demos -q: nothing on stderr" 0 $?
"$inkctl" eval --task remove-obstacle --agent noop --episodes 2 >"$tmp/o" 2>&1; check "eval noop" 0 $?
contains "noop: the obstacle stays" "$tmp/o" "success rate 0%"
"$inkctl" eval --task remove-obstacle --checkpoint "$tmp/r" --episodes 1 >"$tmp/o" 2>&1
check "eval --checkpoint RUN_DIR" 0 $?
! grep -q "note:" "$tmp/o"; check "eval on the checkpoint's own task: no note" 0 $?
"$inkctl" eval --task remove-obstacles --checkpoint "$tmp/r" --episodes 1 >"$tmp/o" 2>&1
check "eval on another task" 0 $?
contains "eval names the task a checkpoint was trained on" "$tmp/o" "was trained on remove-obstacle demonstrations, not remove-obstacles"
"$inkctl" eval --scene "$SRC/scenes/remove-obstacle.json" --agent oracle >"$tmp/o" 2>&1
check "eval --scene" 0 $?
contains "eval --scene prints the steps" "$tmp/o" "step 1: pick"
contains "eval --scene names the layout" "$tmp/o" "remove-obstacle oracle: reward 0.99"
contains "eval of one episode: no standard error" "$tmp/o" "over 1 episode, success rate 100%"
"$inkctl" eval --scene "$SRC/scenes/remove-obstacle.json" --task remove-obstacle --agent oracle >"$tmp/o" 2>&1
check "eval --scene and --task" 2 $?

head -c 30 "$tmp/d/remove-obstacle/episode_0.inkdemo" >"$tmp/bad.inkdemo"
mkdir -p "$tmp/bad/remove-obstacle" && cp "$tmp/bad.inkdemo" "$tmp/bad/remove-obstacle/episode_0.inkdemo"
"$inkctl" train --data "$tmp/bad/remove-obstacle" --out "$tmp/r2" >"$tmp/o" 2>&1; check "truncated demo" 3 $?
contains "error names the file" "$tmp/o" "episode_0.inkdemo:header"
printf 'garbage' >"$tmp/bad.inkckpt"
"$inkctl" eval --task remove-obstacle --checkpoint "$tmp/bad.inkckpt" --episodes 1 >"$tmp/o" 2>&1
check "bad checkpoint" 3 $?
contains "checkpoint error names the file" "$tmp/o" "bad.inkckpt"
"$inkctl" table >/dev/null 2>&1; check "table without arguments" 2 $?
"$inkctl" table --out "$tmp/t" --tasks remove-obstacle --demos 1,10 --write-only >"$tmp/o" 2>&1
check "table --write-only" 0 $?
contains "write-only shows unfinished cells as -" "$tmp/t/table.md" "| remove-obstacle | learned (quick) | - (1.00) | - (1.00) |"
[ ! -d "$tmp/t/demos" ]; check "write-only runs nothing" 0 $?
exit $fail
