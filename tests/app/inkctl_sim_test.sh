#!/usr/bin/env bash
# End-to-end checks of inkctl sim: files written, exit codes, error messages.
set -u
INKCTL="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME EXPECTED_RC ACTUAL_RC
  if [ "$2" != "$3" ]; then echo "FAIL: $1: exit $3, expected $2"; fail=1; else echo "ok: $1"; fi
}
contains() {  # contains NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then echo "ok: $1"; else echo "FAIL: $1: '$3' not in $2:"; cat "$2"; fail=1; fi
}

"$INKCTL" sim --scene "$SRC/scenes/remove-obstacle.json" --out "$tmp/o" >"$tmp/out" 2>"$tmp/err"; check "sim oracle" 0 $?
contains "sim reports the step" "$tmp/out" "step 1: pick"
contains "sim reports the reward" "$tmp/out" "reward 0.99"
for f in final_scene.json summary.json step_00/heightmap.png step_00/colormap.png step_01/heightmap.png \
         step_01/colormap.png step_01/cameras/front.json step_01/cameras/front_color.png \
         step_01/cameras/front_depth.png step_01/cameras/left_depth.png step_01/cameras/right_color.png; do
  [ -s "$tmp/o/$f" ]; check "sim wrote $f" 0 $?
done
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
