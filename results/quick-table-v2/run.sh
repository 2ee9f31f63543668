#!/usr/bin/env bash
# The quick-profile table redone after issue 16's parity fixes (50 test episodes a cell), made by
# ONE commit's binary, built in its own worktree and build folder so main can move on meanwhile.
# Resumable: rerun it and finished cells are skipped, interrupted trainings resume.
# INK_TABLE_WORKTREE=DIR: build in an existing worktree instead (it must be at COMMIT).
#   (setsid nohup nice -n 10 results/quick-table-v2/run.sh COMMIT [OUT] >/dev/null 2>&1 &)
# OUT: the table folder (default this one; a table made with another profile setting, e.g.
# the quick profile's iterations, goes into a new folder: its cells would be refused here).
# Then results/paper-table/commit_cells.sh OUT quick commits cells/, table.md, table.csv, run.log and
# the finished runs' loss.csv (never checkpoints or the demonstrations: the same command
# regenerates them from their seeds).
set -euo pipefail
commit="$(git rev-parse --short "${1:?usage: run.sh COMMIT}")"
root="$(git rev-parse --show-toplevel)"
wt="${INK_TABLE_WORKTREE:-$root/../quick-$commit}"
out="$(realpath -m "${2:-$root/results/quick-table-v2}")"
mkdir -p "$out"
# Checkpoints, demonstrations and logs of the build stay out of git in the new folder too.
[ -f "$out/.gitignore" ] || cp "$root/results/quick-table-v2/.gitignore" "$out/.gitignore"
[ -d "$wt" ] || git -C "$root" worktree add --detach "$wt" "$commit"
# A reused worktree (INK_TABLE_WORKTREE) must hold the commit the log will name.
head="$(git -C "$wt" rev-parse --short HEAD)"
[ "$head" = "$commit" ] || { echo "run.sh: $wt is at $head, not $commit" >&2; exit 2; }
{
  [ -f "$wt/build/CMakeCache.txt" ] || cmake -S "$wt" -B "$wt/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DINK_BUILD_TESTS=OFF -DINK_BUILD_BENCHMARKS=OFF
  nice -n 10 cmake --build "$wt/build" --target inkctl --parallel "$(nproc)"
} >"$out/build.log" 2>&1
echo "$(date -u +%FT%TZ) start: commit $commit, binary $wt/build/app/inkctl/inkctl" >>"$out/run.log"
OMP_WAIT_POLICY=PASSIVE nice -n 10 "$wt/build/app/inkctl/inkctl" table --profile quick --seed 0 \
  --out "$out" >>"$out/run.log" 2>&1
echo "$(date -u +%FT%TZ) end" >>"$out/run.log"
