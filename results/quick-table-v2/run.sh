#!/usr/bin/env bash
# The quick-profile table redone after issue 16's parity fixes (50 test episodes a cell), made by
# ONE commit's binary, built in its own worktree and build folder so main can move on meanwhile.
# Resumable: rerun it and finished cells are skipped, interrupted trainings resume.
#   (setsid nohup nice -n 10 results/quick-table-v2/run.sh COMMIT >/dev/null 2>&1 &)
# Then commit cells/, table.md, table.csv, run.log and the finished runs' loss.csv (never
# checkpoints or the demonstrations: the same command regenerates them from their seeds).
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: run.sh COMMIT}")"
root="$(git rev-parse --show-toplevel)"
wt="${INK_TABLE_WORKTREE:-$root/../quick-$commit}"
out="$root/results/quick-table-v2"
[ -d "$wt" ] || git -C "$root" worktree add --detach "$wt" "$commit"
{
  [ -f "$wt/build/CMakeCache.txt" ] || cmake -S "$wt" -B "$wt/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DINK_BUILD_TESTS=OFF -DINK_BUILD_BENCHMARKS=OFF
  nice -n 10 cmake --build "$wt/build" --target inkctl --parallel "$(nproc)"
} >"$out/build.log" 2>&1
echo "$(date -u +%FT%TZ) start: commit $commit, binary $wt/build/app/inkctl/inkctl" >>"$out/run.log"
OMP_WAIT_POLICY=PASSIVE nice -n 10 "$wt/build/app/inkctl/inkctl" table --profile quick --seed 0 \
  --out "$out" >>"$out/run.log" 2>&1
echo "$(date -u +%FT%TZ) end" >>"$out/run.log"
