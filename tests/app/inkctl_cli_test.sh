#!/usr/bin/env bash
# End-to-end checks of inkctl validate / generate / plan: outputs, files and exit codes.
set -u
INKCTL="$1"
SRC="$2"
. "$(dirname "${BASH_SOURCE[0]}")/cli_test_lib.sh"

"$INKCTL" validate "$SRC"/scenes/*.json >"$tmp/out" 2>"$tmp/err"; check "validate shipped scenes" 0 $?
contains "validate prints ok" "$tmp/out" "real-world-all-in-one.json: ok (3 objects"

printf '{"format": "inkstudio-scene", "version": 1, "objects": [{"id": "b", "kind": "cuboid", "pose": {"x": 0.9, "y": 0.3}, "size": [0.05, -1, 0.05]}]}' >"$tmp/bad.json"
"$INKCTL" validate "$tmp/bad.json" >"$tmp/out" 2>"$tmp/err"; check "validate invalid scene" 1 $?
contains "error names file, field, reason" "$tmp/err" "$tmp/bad.json:objects[0].size[1]: must be > 0 (got -1)"
"$INKCTL" validate "$tmp/missing.json" >"$tmp/out" 2>"$tmp/err"; check "validate unreadable file" 3 $?
contains "unreadable file message" "$tmp/err" "missing.json: cannot open"
head -c 40 "$SRC/scenes/remove-obstacle.json" >"$tmp/trunc.json"
"$INKCTL" plan "$tmp/trunc.json" >"$tmp/out" 2>"$tmp/err"; check "plan truncated scene" 3 $?
contains "truncated scene message" "$tmp/err" "trunc.json:json: parse error"

"$INKCTL" generate --task draw-above-circuit --seed 3 --count 2 --out "$tmp/gen" >"$tmp/out" 2>"$tmp/err"; check "generate" 0 $?
[ -f "$tmp/gen/draw-above-circuit-3.json" ] && [ -f "$tmp/gen/draw-above-circuit-4.json" ]; check "generated files exist" 0 $?
"$INKCTL" generate --task draw-above-circuit --seed 3 --out "$tmp/gen2" >/dev/null 2>&1
cmp -s "$tmp/gen/draw-above-circuit-3.json" "$tmp/gen2/draw-above-circuit-3.json"; check "same seed same file" 0 $?
"$INKCTL" generate --task fly --seed 1 --out "$tmp/x" >"$tmp/out" 2>"$tmp/err"; check "generate unknown task" 2 $?
contains "unknown task message" "$tmp/err" "inkctl generate: --task: expected one of remove-obstacle, "
contains "unknown task named" "$tmp/err" ", all: fly"

"$INKCTL" plan "$tmp/gen/draw-above-circuit-3.json" >"$tmp/out" 2>"$tmp/err"; check "plan blocked circuit" 0 $?
"$INKCTL" plan "$tmp/gen/draw-above-circuit-3.json" --require-feasible >/dev/null 2>&1; check "plan blocked circuit, strict" 1 $?
contains "blocked circuit reported" "$tmp/out" "circuit B: infeasible"
contains "what cuts it" "$tmp/out" "cut by circuit A's ink at ("
contains "what fixes it" "$tmp/out" "would make B feasible: reward 0.50 -> "
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --json >"$tmp/why.json" 2>"$tmp/err"; check "plan --json of a blocked scene" 0 $?
python3 - "$tmp/why.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
a, b = d["circuits"]
assert not b["feasible"] and b["blocked_by"] == [{"kind": "object", "id": "obstacle1", "text": "obstacle1"}], b["blocked_by"]
assert "x" in b["cut"] and b["no_single_move"] is False
s = b["suggestions"][0]
assert s["kind"] == "remove_object" and s["object"] == "obstacle1" and s["feasible_after"], s
assert s["reward_before"] < 0.6 < 0.95 < s["reward_after"], s
assert "blocked_by" not in a and a["suggestions"] == []
print("ok: json blocked_by and suggestions")
PY
"$INKCTL" plan "$tmp/gen/draw-above-circuit-3.json" --oracle --json --png "$tmp/p.png" >"$tmp/out.json" 2>"$tmp/err"; check "plan after oracle" 0 $?
python3 - "$tmp/out.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["planner"] == "anyangle" and d["oracle"] is True
a, b = d["circuits"]
assert a["feasible"] and b["feasible"], d
assert d["total_reward"] >= 0.9, d["total_reward"]
assert abs(a["resistance_ohm"] - 2.0 * a["length_m"] / 0.004) < 1e-6
assert len(b["path"]) >= 2 and max(p[2] for p in b["path"]) > 0.011  # B climbs the ramp deck
print("ok: json output")
PY
[ "$(head -c 8 "$tmp/p.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ]; check "png written" 0 $?
"$INKCTL" plan "$SRC/scenes/remove-obstacle.json" --planner dijkstra >/dev/null 2>&1; check "bad planner name" 2 $?
"$INKCTL" plan "$SRC/scenes/real-world-all-in-one.json" --planner paper >"$tmp/out" 2>&1; check "paper planner runs" 0 $?
contains "paper planner named" "$tmp/out" "planner paper"
"$INKCTL" frobnicate >/dev/null 2>&1; check "unknown command" 2 $?
"$INKCTL" --help >"$tmp/out"; check "help" 0 $?
contains "help lists plan" "$tmp/out" "plan       plan both ink circuits"

# One grammar (CLI11): --opt value and --opt=value, one-line usage errors, --json, -q.
ro="$SRC/scenes/remove-obstacle.json"
"$INKCTL" plan "$ro" --planner=anyangle >"$tmp/out" 2>"$tmp/err"; check "plan --planner=anyangle" 0 $?
contains "planner=anyangle named" "$tmp/out" "planner anyangle"
"$INKCTL" plan "$ro" --planner=bogus >"$tmp/out" 2>"$tmp/err"; check "plan --planner=bogus" 2 $?
contains "bad planner message" "$tmp/err" "inkctl plan: --planner: expected one of anyangle, paper, reference: bogus"
[ "$(wc -l <"$tmp/err")" = 1 ] && [ ! -s "$tmp/out" ]; check "a usage error is one line on stderr" 0 $?
"$INKCTL" plan "$ro" --frobnicate >"$tmp/out" 2>"$tmp/err"; check "unknown option" 2 $?
contains "unknown option named" "$tmp/err" "inkctl plan: --frobnicate: unknown option"
"$INKCTL" validate "$ro" --bogus >"$tmp/out" 2>"$tmp/err"; check "validate unknown option" 2 $?
contains "validate unknown option named" "$tmp/err" "inkctl validate: --bogus: unknown option"
"$INKCTL" plan >"$tmp/out" 2>"$tmp/err"; check "plan without a file" 2 $?
contains "missing file named" "$tmp/err" "inkctl plan: FILE: required"
"$INKCTL" generate --task draw-above-circuit --out "$tmp/x" >"$tmp/out" 2>"$tmp/err"; check "generate without --seed" 2 $?
contains "missing --seed named" "$tmp/err" "inkctl generate: --seed: required"
"$INKCTL" generate --task draw-above-circuit --seed=-1 --out "$tmp/x" >"$tmp/out" 2>"$tmp/err"; check "generate negative seed" 2 $?
contains "bad seed message" "$tmp/err" "inkctl generate: --seed: expected a whole number: -1"
"$INKCTL" plan --help >"$tmp/out" 2>"$tmp/err"; check "plan --help" 0 $?
contains "plan --help on stdout names --planner" "$tmp/out" "--planner"
"$INKCTL" >"$tmp/out" 2>"$tmp/err"; check "no command" 2 $?

"$INKCTL" validate "$SRC"/scenes/*.json "$tmp/bad.json" "$tmp/missing.json" --json >"$tmp/v.json" 2>"$tmp/err"
check "validate --json, some invalid" 3 $?
python3 - "$tmp/v.json" "$SRC/scenes/real-world-all-in-one.json" "$tmp/bad.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
files = {f["file"]: f for f in d["files"]}
assert d["valid"] is False
rw, bad = files[sys.argv[2]], files[sys.argv[3]]
assert rw["valid"] and rw["objects"] == 3 and rw["errors"] == [], rw
assert not bad["valid"] and not bad["unreadable"], bad
assert {"field": "objects[0].size[1]", "reason": "must be > 0 (got -1)"} in bad["errors"], bad
assert [f for f in d["files"] if f.get("unreadable")], d
print("ok: validate --json")
PY
"$INKCTL" validate "$ro" --json | python3 -c 'import json,sys; json.load(sys.stdin)'; check "validate --json parses" 0 $?

"$INKCTL" generate --task=draw-above-circuit --seed=3 --out="$tmp/gen3" --json >"$tmp/g.json" 2>"$tmp/err"
check "generate --opt=value --json" 0 $?
cmp -s "$tmp/gen/draw-above-circuit-3.json" "$tmp/gen3/draw-above-circuit-3.json"; check "--opt=value same file as --opt value" 0 $?
python3 - "$tmp/g.json" "$tmp/gen3/draw-above-circuit-3.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["planner"] == "anyangle" and len(d["scenes"]) == 1, d
s = d["scenes"][0]
assert s["file"] == sys.argv[2] and s["task"] == "draw-above-circuit" and s["seed"] == 3, s
assert s["reward_after"] > s["reward_before"], s
print("ok: generate --json")
PY
"$INKCTL" -q plan "$tmp/gen3/draw-above-circuit-3.json" --oracle --planner=paper --json >"$tmp/pq.json" 2>"$tmp/err"
check "-q before the command" 0 $?
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["planner"] == "paper"' "$tmp/pq.json"; check "plan --planner=paper --json" 0 $?
"$INKCTL" validate "$ro" -q >"$tmp/out" 2>"$tmp/err"; check "-q after the command" 0 $?

if [ $fail -ne 0 ]; then echo "inkctl CLI test FAILED"; exit 1; fi
echo "inkctl CLI test passed"
