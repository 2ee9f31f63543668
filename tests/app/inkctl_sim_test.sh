#!/usr/bin/env bash
# End-to-end checks of inkctl sim: files written, exit codes, error messages.
set -u
INKCTL="$1"
SRC="$2"
. "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"

"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/o" >"$tmp/out" 2>"$tmp/err"; check "sim oracle" 0 $?
contains "sim reports the step" "$tmp/out" "step 1: pick"
contains "sim reports the reward" "$tmp/out" "reward 0.99"
for f in final_scene.json summary.json step_00/heightmap.png step_00/colormap.png step_01/heightmap.png \
         step_01/colormap.png step_01/cameras/front.json step_01/cameras/front_color.png \
         step_01/cameras/front_depth.png step_01/cameras/left_depth.png step_01/cameras/right_color.png; do
  [ -s "$tmp/o/$f" ]; check "sim wrote $f" 0 $?
done
file "$tmp/o/step_01/heightmap_raw.png" | grep -q "16-bit grayscale"; check "raw heights are 16-bit grey" 0 $?
file "$tmp/o/step_01/heightmap.png" | grep -q "RGB"; check "heightmap picture is colour" 0 $?
# Planning on what the cameras saw: before the step the obstacle on the power- electrode cuts
# circuit B off; after it (moved to the waste zone) both circuits are drawable.
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --capture "$tmp/o/step_00/cameras" >"$tmp/out" 2>"$tmp/err"
check "plan --capture before the step" 0 $?
contains "capture named" "$tmp/out" "on capture $tmp/o/step_00/cameras"
contains "B cut off on the captured surface" "$tmp/out" "circuit B: infeasible"
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --capture="$tmp/o/step_01/cameras" --json >"$tmp/out" 2>"$tmp/err"
check "plan --capture after the step" 0 $?
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert all(c["feasible"] for c in j["circuits"]), j; assert j["capture"]' "$tmp/out"
check "both circuits feasible on the captured surface after the step" 0 $?
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --capture "$tmp/o/step_01/cameras" --oracle >"$tmp/out" 2>"$tmp/err"
check "plan --capture with --oracle" 2 $?
contains "capture excludes oracle" "$tmp/err" "inkctl plan: --oracle: cannot be combined with --capture"
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --capture "$tmp/nope" >"$tmp/out" 2>"$tmp/err"
check "plan --capture of a missing folder" 3 $?
"$INKCTL" sim --help >"$tmp/out" 2>&1; check "sim --help" 0 $?
contains "help names the raw heights" "$tmp/out" "heightmap_raw.png  16-bit grey heights in 0.1 mm"
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/oa" --with-arm >"$tmp/out" 2>"$tmp/err"; check "sim --with-arm" 0 $?
for f in step_01/grasp/colormap.png step_01/grasp/heightmap.png step_01/grasp/cameras/front_color.png; do
  [ -s "$tmp/oa/$f" ]; check "sim --with-arm wrote $f" 0 $?
done
cmp -s "$tmp/o/step_01/cameras/front_color.png" "$tmp/oa/step_01/cameras/front_color.png"
check "the arm shows in the --with-arm camera images" 1 $?
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/og" --grasp sideways >"$tmp/out" 2>"$tmp/err"
check "sim --grasp bad value" 2 $?
contains "bad --grasp message" "$tmp/err" "inkctl sim: --grasp: expected one of constraint, contact: sideways"
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/og" --grasp constraint >"$tmp/out" 2>"$tmp/err"
check "sim --grasp constraint" 0 $?
"$INKCTL" sim --scene "$SRC/scenes/draw-above-circuit.json" --out "$tmp/oc" --calibration-error 1,0,5 >"$tmp/out" 2>"$tmp/err"
check "12 mm ramp with the rig 5 mm high, open loop, fails" 1 $?
contains "too high closes on nothing" "$tmp/out" "nothing grasped"
"$INKCTL" sim --scene "$SRC/scenes/draw-above-circuit.json" --out "$tmp/oc" --calibration-error 1,0,5 --z-uncertainty 5 >"$tmp/out" 2>"$tmp/err"
check "12 mm ramp with the rig 5 mm high and --z-uncertainty 5" 0 $?
# Inverted electrodes, one step: circuit A is drawn before the first observation (step_00).
head -2 "$tmp/out" | grep -q "circuit A drawn: feasible"; check "A drawn at reset, before step 1" 0 $?
grep -q '"drawn_at_reset"' "$tmp/oc/summary.json"; check "summary lists A as drawn at reset" 0 $?
"$INKCTL" sim --scene "$SRC/scenes/draw-above-circuit.json" --out "$tmp/oc" --calibration-error 1,5 >"$tmp/out" 2>"$tmp/err"
check "sim --calibration-error needs three values" 2 $?
contains "bad --calibration-error message" "$tmp/err" "--calibration-error: expected X,Y,Z in mm"
"$INKCTL" sim --scene "$SRC/scenes/draw-above-circuit.json" --out "$tmp/oc" --z-uncertainty -1 >"$tmp/out" 2>"$tmp/err"
check "sim --z-uncertainty negative" 2 $?
contains "bad --z-uncertainty message" "$tmp/err" "--z-uncertainty: expected 0..20 (mm): -1"
"$INKCTL" validate "$tmp/o/final_scene.json" >"$tmp/out" 2>"$tmp/err"; check "final scene is valid" 0 $?

printf '{"actions": [{"pick": {"x": 0.05, "y": 0.05, "yaw": 0}, "place": {"x": 0.3, "y": 0.3, "yaw": 0}}]}' >"$tmp/a.json"
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --actions "$tmp/a.json" --out "$tmp/o2" >"$tmp/out" 2>"$tmp/err"
check "sim failed pick exits 1" 1 $?
contains "failed pick status" "$tmp/out" "nothing grasped"

printf '{"actions": [{"pick": {"x": 0.05, "yaw": 0}, "place": {"x": 0.3, "y": 0.3, "yaw": 0}}]}' >"$tmp/bad.json"
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --actions "$tmp/bad.json" --out "$tmp/o3" >"$tmp/out" 2>"$tmp/err"
check "sim bad actions exits 3" 3 $?
contains "bad actions names the field" "$tmp/err" "bad.json:actions[0].pick.y: missing or not a number"
"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" >"$tmp/out" 2>"$tmp/err"; check "sim without --out" 2 $?
exit $fail
