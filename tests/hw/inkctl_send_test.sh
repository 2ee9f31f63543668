#!/usr/bin/env bash
# End to end: two `inkctl emulate` devices on pseudo-terminals, `inkctl send` refusing an
# unapproved, a wrongly approved and a changed plan, then streaming the approved one.
# usage: inkctl_send_test.sh INKCTL PLAN WORKDIR
set -u
inkctl="$1"
work="$3"
rm -rf "$work"
mkdir -p "$work"
plan="$work/plan.json"
cp "$2" "$plan"
arm_pid=""
pump_pid=""
grbl_pid=""
cleanup() {
  [ -n "$arm_pid" ] && kill "$arm_pid" 2>/dev/null
  [ -n "$pump_pid" ] && kill "$pump_pid" 2>/dev/null
  [ -n "$grbl_pid" ] && kill "$grbl_pid" 2>/dev/null
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# Replaces the arm emulator by one started with extra options "$2..."; its output goes to
# $work/$1.out and its pty path to $arm.
restart_arm() {
  local name="$1"
  shift
  kill "$arm_pid"
  "$inkctl" emulate --profile arm --time-scale 0.001 "$@" >"$work/$name.out" 2>"$work/$name.err" &
  arm_pid=$!
  for _ in $(seq 1 200); do [ -s "$work/$name.out" ] && break; sleep 0.05; done
  arm=$(head -n1 "$work/$name.out")
}

"$inkctl" emulate --profile arm --time-scale 0.001 >"$work/arm.out" 2>"$work/arm.err" &
arm_pid=$!
"$inkctl" emulate --profile pump --time-scale 0.001 >"$work/pump.out" 2>"$work/pump.err" &
pump_pid=$!
for _ in $(seq 1 200); do  # bounded wait for both emulators to print their pty paths
  [ -s "$work/arm.out" ] && [ -s "$work/pump.out" ] && break
  sleep 0.05
done
arm=$(head -n1 "$work/arm.out")
pump=$(head -n1 "$work/pump.out")
[ -c "$arm" ] && [ -c "$pump" ] || fail "emulators did not start ($arm, $pump)"

"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" 2>"$work/unapproved.err"
rc=$?
[ "$rc" -eq 1 ] || fail "unapproved plan: exit $rc, want 1"
grep -q "not approved" "$work/unapproved.err" || fail "no refusal message"
hash=$(grep -o 'hash [0-9a-f]\{64\}' "$work/unapproved.err" | head -n1 | cut -d' ' -f2)
[ "${#hash}" -eq 64 ] || fail "no plan hash in: $(cat "$work/unapproved.err")"

"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" \
  --approve-hash 0000000000000000000000000000000000000000000000000000000000000000 2>"$work/wrong.err"
rc=$?
[ "$rc" -eq 1 ] || fail "wrong approval: exit $rc, want 1"
grep -q "changed since approval" "$work/wrong.err" || fail "no changed-plan message"

sed 's/"speed": 0.02,/"speed": 0.021,/' "$plan" >"$work/changed.json"
cmp -s "$plan" "$work/changed.json" && fail "the edit did not change the plan"
"$inkctl" send --plan "$work/changed.json" --arm "$arm" --pump "$pump" --approve-hash "$hash" 2>"$work/changed.err"
rc=$?
[ "$rc" -eq 1 ] || fail "changed plan: exit $rc, want 1"

"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/session.log" --banner-timeout 1000 2>"$work/send.err"
rc=$?
[ "$rc" -eq 0 ] || fail "approved plan: exit $rc: $(cat "$work/send.err")"
grep -q ' arm > G21 G90\\n$' "$work/session.log" || fail "session log lacks the first arm line"
grep -q ' pump > M3 S500\\n$' "$work/session.log" || fail "session log lacks the pump on"
sent=$(grep -c ' arm > [^?]' "$work/session.log")
lines=$("$inkctl" send --plan "$plan" --print | grep -c '^arm |')
[ "$lines" -gt 20 ] || fail "--print listed only $lines arm lines"
[ "$sent" -ge "$lines" ] || fail "only $sent of $lines arm lines logged"

# --print runs send's checks: an invalid plan is refused by name and path, exit 1.
sed 's/"speed": 0.02,/"speed": 0.5,/' "$plan" >"$work/fast.json"
"$inkctl" send --plan "$work/fast.json" --print >"$work/fast.out" 2>"$work/fast.err"
rc=$?
[ "$rc" -eq 1 ] || fail "--print of an invalid plan: exit $rc, want 1"
grep -q "^$work/fast.json:steps\[[0-9]*\].speed: must be in" "$work/fast.err" || fail "--print: no refusal: $(cat "$work/fast.err")"
grep -q "send would refuse this plan" "$work/fast.err" || fail "--print: no summary"
grep -q "^; approval: not approved" "$work/fast.out" || fail "--print: no approval status"
"$inkctl" send --plan "$plan" --print --rig grbl >/dev/null 2>"$work/grbl.err"
rc=$?
[ "$rc" -eq 1 ] || fail "--print --rig grbl of a pick/place plan: exit $rc, want 1"
grep -q "^$plan:steps\[0\]: pick/place needs the arm bridge" "$work/grbl.err" || fail "--print names no file: $(cat "$work/grbl.err")"

# A fault on the arm's 12th line: the pump is forced off and the operator confirms the resume.
restart_arm arm2 --error-on-line 12
echo n | "$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/declined.log" --banner-timeout 1000 --resume-prompt 2>"$work/declined.err"
rc=$?
[ "$rc" -eq 4 ] || fail "declined resume: exit $rc, want 4: $(cat "$work/declined.err")"
grep -q "error:20" "$work/declined.err" || fail "fault not reported: $(cat "$work/declined.err")"
grep -q "resume with: --from" "$work/declined.err" || fail "no resume point reported"
restart_arm arm3 --error-on-line 12
echo y | "$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/resumed.log" --banner-timeout 1000 --resume-prompt 2>"$work/resumed.err"
rc=$?
[ "$rc" -eq 0 ] || fail "confirmed resume: exit $rc: $(cat "$work/resumed.err")"
grep -q "fault after" "$work/resumed.err" || fail "no fault before the resume"
grep -q ' pump > M5\\n$' "$work/resumed.log" || fail "pump not forced off"
grep -q ' arm > \$X\\n$' "$work/resumed.log" || fail "resume did not unlock the arm"
# An alarm on the arm's 12th line: GRBL stays in alarm, so a fresh send finds it at the
# handshake, sends nothing and says what to do; with --unlock it clears it with $X and streams.
restart_arm arm4 --alarm-on-line 12
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/alarm.log" --banner-timeout 1000 </dev/null 2>"$work/alarm.err"
rc=$?
[ "$rc" -eq 4 ] || fail "alarm: exit $rc, want 4: $(cat "$work/alarm.err")"
grep -q -- "--from [0-9]* --unlock" "$work/alarm.err" || fail "no unlock advice: $(cat "$work/alarm.err")"
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/fresh.log" --banner-timeout 1000 </dev/null 2>"$work/fresh.err"
rc=$?
[ "$rc" -eq 4 ] || fail "fresh send in alarm: exit $rc, want 4: $(cat "$work/fresh.err")"
grep -q "arm is in alarm" "$work/fresh.err" || fail "alarm not found at the handshake: $(cat "$work/fresh.err")"
grep -q -- "--unlock" "$work/fresh.err" || fail "no --unlock advice: $(cat "$work/fresh.err")"
grep -q ' host # handshake refused: arm is in alarm' "$work/fresh.log" || fail "refusal not logged"
grep -q ' arm > G21 G90' "$work/fresh.log" && fail "a line was sent to the locked arm"
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" --unlock \
  --log "$work/unlocked.log" --banner-timeout 1000 </dev/null 2>"$work/unlocked.err"
rc=$?
[ "$rc" -eq 0 ] || fail "send --unlock: exit $rc: $(cat "$work/unlocked.err")"
grep -q ' arm > \$X\\n$' "$work/unlocked.log" || fail "--unlock sent no \$X"
# A send from a later line warns that the arm must stand where the program left it (a board that
# resets on open forgets its position without an alarm).
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" --from 5 \
  --log "$work/from.log" --banner-timeout 1000 </dev/null 2>"$work/from.err"
rc=$?
[ "$rc" -eq 0 ] || fail "send --from 5: exit $rc: $(cat "$work/from.err")"
grep -q "resuming: the arm must stand where the program left it" "$work/from.err" ||
  fail "no position warning on --from: $(cat "$work/from.err")"
grep -q ' host # resuming: the arm must stand' "$work/from.log" || fail "warning not logged"
# The operator confirms the unlock at the prompt instead of --unlock.
restart_arm arm5 --alarm-on-line 12
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/alarm5.log" --banner-timeout 1000 </dev/null 2>/dev/null
echo y | "$inkctl" send --plan "$plan" --arm "$arm" --pump "$pump" --approve-hash "$hash" \
  --log "$work/confirmed.log" --banner-timeout 1000 --resume-prompt 2>"$work/confirmed.err"
rc=$?
[ "$rc" -eq 0 ] || fail "confirmed unlock: exit $rc: $(cat "$work/confirmed.err")"
grep -q "clear the alarm with \$X now?" "$work/confirmed.err" || fail "no unlock prompt"

# A stock GRBL board is accepted as the pump, refused as the arm (with a hint).
"$inkctl" emulate --profile grbl --time-scale 0.001 >"$work/grbl.out" 2>"$work/grbl.err" &
grbl_pid=$!
for _ in $(seq 1 200); do [ -s "$work/grbl.out" ] && break; sleep 0.05; done
grbl=$(head -n1 "$work/grbl.out")
"$inkctl" send --plan "$plan" --arm "$arm" --pump "$grbl" --approve-hash "$hash" \
  --log "$work/grbl-pump.log" --banner-timeout 1000 </dev/null 2>"$work/grbl-pump.err"
rc=$?
[ "$rc" -eq 0 ] || fail "stock GRBL as the pump: exit $rc: $(cat "$work/grbl-pump.err")"
grep -q ' pump # connected to "Grbl 1.1h' "$work/grbl-pump.log" || fail "pump not the GRBL board"
"$inkctl" send --plan "$plan" --arm "$grbl" --pump "$pump" --approve-hash "$hash" \
  --log "$work/grbl-arm.log" --banner-timeout 1000 </dev/null 2>"$work/grbl-arm.err"
rc=$?
kill "$grbl_pid" 2>/dev/null
[ "$rc" -eq 4 ] || fail "stock GRBL as the arm: exit $rc, want 4"
grep -q "use --rig grbl" "$work/grbl-arm.err" || fail "no --rig grbl hint: $(cat "$work/grbl-arm.err")"
grep -q 'arm # handshake refused: arm: unexpected device' "$work/grbl-arm.log" || fail "refusal not logged"
echo "ok: refused 3 times, streamed $lines arm lines, declined and confirmed a resume, unlocked an alarm twice, GRBL as pump"
