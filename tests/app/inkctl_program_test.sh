#!/usr/bin/env bash
# End-to-end checks of inkctl program and inkctl approve: plan files written, approval recorded,
# exit codes and messages; the approved plan is accepted by `inkctl send --print`'s hash.
set -u
INKCTL="$1"
SRC="$2"
. "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"
rw="$SRC/scenes/real-world-all-in-one.json"

"$INKCTL" program --help >"$tmp/out" 2>&1; check "program --help" 0 $?
contains "program help names --actions" "$tmp/out" "--actions"
"$INKCTL" approve --help >"$tmp/out" 2>&1; check "approve --help" 0 $?
"$INKCTL" program "$rw" >"$tmp/out" 2>"$tmp/err"; check "program without --out" 2 $?
"$INKCTL" program "$rw" --oracle --actions x.json --out "$tmp/p.json" >"$tmp/out" 2>"$tmp/err"
check "program --oracle with --actions" 2 $?
"$INKCTL" program "$rw" --planner fast --out "$tmp/p.json" >"$tmp/out" 2>"$tmp/err"; check "program bad planner" 2 $?

# The real-world scene with its oracle: inverted electrodes, so A is drawn before the last move.
"$INKCTL" program "$rw" --oracle --out "$tmp/rw.json" >"$tmp/out" 2>"$tmp/err"; check "program oracle" 0 $?
contains "step 2 is stroke A" "$tmp/out" "step 2: stroke A"
contains "step 3 is the last pick" "$tmp/out" "step 3: pick ramp"
contains "step 4 is stroke B" "$tmp/out" "step 4: stroke B"
contains "not approved yet" "$tmp/out" "(not approved)"
"$INKCTL" send --plan "$tmp/rw.json" --arm /dev/null --pump /dev/null >"$tmp/out" 2>"$tmp/err"
check "send refuses the unapproved plan" 1 $?
hash=$("$INKCTL" send --plan "$tmp/rw.json" --print | head -1 | cut -d' ' -f3 | tr -d ,)

"$INKCTL" approve "$tmp/rw.json" >"$tmp/out" 2>"$tmp/err"; check "approve without --by" 2 $?
"$INKCTL" approve "$tmp/rw.json" --by "  " >"$tmp/out" 2>"$tmp/err"; check "approve empty name" 1 $?
contains "empty name message" "$tmp/err" "approval.by: the operator's name is empty"
"$INKCTL" approve "$tmp/rw.json" --by Ada --hash 0000 >"$tmp/out" 2>"$tmp/err"; check "approve wrong hash" 1 $?
"$INKCTL" approve "$tmp/rw.json" --by "Ada Lovelace" --hash "$hash" >"$tmp/out" 2>"$tmp/err"
check "approve" 0 $?
contains "approve prints the hash" "$tmp/out" "approved by Ada Lovelace at 20"
contains "approval in the file" "$tmp/rw.json" "\"by\": \"Ada Lovelace\""
contains "approved hash in the file" "$tmp/rw.json" "\"hash\": \"$hash\""
ls "$tmp" | grep -q '\.tmp' ; check "no temp file left" 1 $?
# Approving changes no content: the hash the streamer checks is the same.
hash2=$("$INKCTL" send --plan "$tmp/rw.json" --print | head -1 | cut -d' ' -f3 | tr -d ,)
[ "$hash" = "$hash2" ]; check "approval keeps the plan hash" 0 $?
"$INKCTL" send --plan="$tmp/rw.json" --print --json >"$tmp/sp.json" 2>"$tmp/err"; check "send --print --json" 0 $?
python3 - "$tmp/sp.json" "$hash" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["plan_hash"] == sys.argv[2] and d["approval"] == "approved" and d["sendable"], d
assert d["rig"] == "arm+pump" and d["issues"] == [] and len(d["program_hash"]) == 64, d
assert {l["device"] for l in d["lines"]} == {"arm", "pump"} and d["lines"][0]["text"], d["lines"][:2]
print("ok: send --print --json")
PY
"$INKCTL" send --plan "$tmp/rw.json" --json >"$tmp/out" 2>"$tmp/err"; check "send --json without --print" 2 $?
contains "--json needs --print" "$tmp/err" "inkctl send: --json: needs --print"
# A changed plan is stale: send refuses it.
sed -e 's/"speed": 0.02/"speed": 0.021/' "$tmp/rw.json" >"$tmp/rw2.json"
"$INKCTL" send --plan "$tmp/rw2.json" --arm /dev/null --pump /dev/null >"$tmp/out" 2>"$tmp/err"
check "send refuses a changed plan" 1 $?
contains "changed since approval" "$tmp/err" "changed since approval"

# An action list: the object under each pick moves with the gripper.
printf '{"actions": [{"pick": {"x": 0.711, "y": 0.2097, "yaw": 0}, "place": {"x": 0.16, "y": 0.535, "yaw": 1.5708}}]}' >"$tmp/a.json"
"$INKCTL" program "$SRC/scenes/remove-obstacle.json" --actions "$tmp/a.json" --out "$tmp/ro.json" >"$tmp/out" 2>"$tmp/err"
check "program --actions" 0 $?
contains "picks obstacle1" "$tmp/out" "step 0: pick obstacle1"
contains "then stroke A" "$tmp/out" "step 1: stroke A"
printf '{"actions": [{"pick": {"x": 0.05, "y": 0.05, "yaw": 0}, "place": {"x": 0.3, "y": 0.3, "yaw": 0}}]}' >"$tmp/none.json"
"$INKCTL" program "$SRC/scenes/remove-obstacle.json" --actions "$tmp/none.json" --out "$tmp/n.json" >"$tmp/out" 2>"$tmp/err"
check "pick on nothing" 1 $?
contains "pick on nothing names the field" "$tmp/err" "none.json:actions[0].pick: no movable object"
[ ! -e "$tmp/n.json" ]; check "nothing written for a bad action" 0 $?
printf '{"actions": [{"pick": {"x": 0.05}, "place": {}}]}' >"$tmp/bad.json"
"$INKCTL" program "$SRC/scenes/remove-obstacle.json" --actions "$tmp/bad.json" --out "$tmp/n.json" >"$tmp/out" 2>"$tmp/err"
check "bad actions file" 3 $?
contains "bad actions names the field" "$tmp/err" "bad.json:actions[0].pick.y: missing or not a number"
"$INKCTL" program "$tmp/missing.json" --out "$tmp/n.json" >"$tmp/out" 2>"$tmp/err"; check "missing scene" 3 $?
"$INKCTL" approve "$tmp/missing.json" --by Ada >"$tmp/out" 2>"$tmp/err"; check "approve missing plan" 3 $?
# Without moves the real-world layout blocks a circuit: written, but exit 1.
printf '[]' >"$tmp/empty.json"
"$INKCTL" program "$rw" --actions "$tmp/empty.json" --out "$tmp/e.json" >"$tmp/out" 2>"$tmp/err"
check "blocked circuit exits 1" 1 $?
contains "blocked circuit is named" "$tmp/out" ": no path"

# Export: an approved drawing-only plan as one stock-GRBL file = the lines send --rig grbl sends.
printf '{"actions": []}' >"$tmp/noact.json"
"$INKCTL" program "$SRC/scenes/bridge-forbidden-zone.json" --actions "$tmp/noact.json" --out "$tmp/d.json" >/dev/null 2>&1
"$INKCTL" export "$tmp/d.json" --out "$tmp/d.nc" >"$tmp/out" 2>"$tmp/err"; check "export refuses an unapproved plan" 1 $?
contains "export says why" "$tmp/err" "refusing: the plan is not approved"
[ ! -e "$tmp/d.nc" ]; check "nothing exported" 0 $?
"$INKCTL" approve "$tmp/d.json" --by "Ada (QA)" >/dev/null 2>&1
"$INKCTL" export "$tmp/d.json" --out "$tmp/d.nc" >"$tmp/out" 2>"$tmp/err"; check "export --rig grbl" 0 $?
contains "export header names the approval" "$tmp/d.nc" "(approved by Ada _QA_ at "
tail -n +6 "$tmp/d.nc" >"$tmp/body"
"$INKCTL" send --plan "$tmp/d.json" --rig grbl --print | grep -v '^;' | sed 's/^arm | //' >"$tmp/sent"
cmp -s "$tmp/body" "$tmp/sent"; check "exported lines are send's lines" 0 $?
LC_ALL=C grep -q '[^ -~]' "$tmp/d.nc"; check "no byte outside printable ASCII" 1 $?
"$INKCTL" export "$rw" --out "$tmp/x.nc" --rig=arm >"$tmp/out" 2>"$tmp/err"; check "export of a scene file" 3 $?
"$INKCTL" approve "$tmp/rw.json" --by Ada >/dev/null 2>&1
"$INKCTL" export "$tmp/rw.json" --out "$tmp/rw.nc" --rig=arm >"$tmp/out" 2>"$tmp/err"; check "export --rig=arm" 0 $?
[ -s "$tmp/rw.arm.nc" ] && [ -s "$tmp/rw.pump.nc" ]; check "arm and pump files" 0 $?
"$INKCTL" export "$tmp/rw.json" --rig arm --trajectory "$tmp/rw.csv" >"$tmp/out" 2>"$tmp/err"
check "export --trajectory" 0 $?
contains "trajectory header" "$tmp/rw.csv" "t_s,step,line,x_m,y_m,z_m,yaw_rad,gripper,pump"
grep -q ',1,[01]$' "$tmp/rw.csv"; check "the gripper closes in the trajectory" 0 $?
"$INKCTL" export "$tmp/rw.json" --out "$tmp/rw.nc" >"$tmp/out" 2>"$tmp/err"; check "moves on stock GRBL refused" 1 $?
contains "no gripper on stock GRBL" "$tmp/err" "stock GRBL has no gripper"
"$INKCTL" export "$tmp/rw.json" --out "$tmp/rw.nc" --rig plotter >"$tmp/out" 2>"$tmp/err"; check "export bad --rig" 2 $?
contains "bad --rig message" "$tmp/err" "--rig: expected one of grbl, arm"
exit $fail
