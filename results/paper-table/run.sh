#!/usr/bin/env bash
# The paper's table at the paper's settings (320 x 240, ResNet43_8s, k = 8, crop 64, 1,000
# iterations, 100 test episodes per cell), made by ONE commit's binary: that commit is built in
# its own worktree and build folder, so main can move on while the table runs (days on 2 cores).
# Resumable: rerun it and finished cells are skipped, interrupted trainings resume.
#   results/paper-table/run.sh COMMIT      (COMMIT: the one the table is made on)
# Then commit each finished cell: results/paper-table/commit_cells.sh
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: run.sh COMMIT}")"
root="$(git rev-parse --show-toplevel)"
wt="${INK_TABLE_WORKTREE:-$root/../table-$commit}"
[ -d "$wt" ] || git -C "$root" worktree add --detach "$wt" "$commit"
# Only the inkctl target (no tests, benchmarks or app): packages as tools/setup.sh installs them.
{
  [ -f "$wt/build/CMakeCache.txt" ] || cmake -S "$wt" -B "$wt/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DINK_BUILD_TESTS=OFF -DINK_BUILD_BENCHMARKS=OFF
  nice -n 10 cmake --build "$wt/build" --target inkctl --parallel "$(nproc)"
} >"$root/results/paper-table/build.log" 2>&1
out="$root/results/paper-table"
echo "$(date -u +%FT%TZ) start: commit $commit, binary $wt/build/app/inkctl/inkctl" >>"$out/run.log"
OMP_WAIT_POLICY=PASSIVE nice -n 10 "$wt/build/app/inkctl/inkctl" table --profile paper --seed 0 \
  --out "$out" >>"$out/run.log" 2>&1
echo "$(date -u +%FT%TZ) end" >>"$out/run.log"
