#!/usr/bin/env bash
# Screenshots of every InkStudio tab for docs/app.md and the README: runs build/app/inkstudio
# under xvfb-run (1600 x 1000) and captures the whole screen with imagemagick's
# `import -window root`. Each shot uses a fresh settings folder, so no saved layout or
# recovery prompt gets in the way.
#   bash tools/screenshots.sh [BUILD_DIR]      -> docs/screenshots/*.png
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
app="$build/app/inkstudio/inkstudio"
out="$root/docs/screenshots"
scene="$root/scenes/real-world-all-in-one.json"
[ -x "$app" ] || { echo "screenshots: $app not built (cmake --build build --target inkstudio)" >&2; exit 1; }
command -v xvfb-run >/dev/null && command -v import >/dev/null ||
  { echo "screenshots: needs xvfb-run and imagemagick's import" >&2; exit 1; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# shot NAME SECONDS ARGS...: start the app with ARGS, wait, capture, quit. shot_bin (another
# program), shot_crop (WxH+X+Y of the screen) and shot_scroll (X,Y: scroll the widget there to
# its end with the mouse wheel, xdotool) may be set for one call.
shot() {
  local name="$1" wait="$2"
  shift 2
  local home="$tmp/$name"
  mkdir -p "$home"
  SHOT_SCROLL="${shot_scroll:-}" HOME="$home" XDG_CONFIG_HOME="$home/config" \
    XDG_DATA_HOME="$home/data" XDG_RUNTIME_DIR="$home" \
    xvfb-run -a -s "-screen 0 1600x1000x24" bash -c '
      "$0" "$@" >"'"$home"'/log" 2>&1 &
      pid=$!
      sleep '"$wait"'
      if [ -n "$SHOT_SCROLL" ]; then
        xdotool mousemove ${SHOT_SCROLL%,*} ${SHOT_SCROLL#*,}
        for i in $(seq 40); do xdotool click 5; done
        sleep 1
      fi
      import -window root '"${shot_crop:+-crop $shot_crop}"' "'"$out/$name.png"'"
      kill $pid
      wait $pid 2>/dev/null || true' "${shot_bin:-$app}" "$@"
  echo "screenshots: $out/$name.png"
}

shot scene 4 "$scene" --select cuboid
shot scene-after-oracle 4 "$scene" --plan-after-oracle
shot heightmap 4 "$scene" --tab Heightmap --heightmap exact:height
shot heightmap-fused-difference 8 "$scene" --tab Heightmap --heightmap fused:difference
shot heightmap-cost-b 4 "$scene" --tab Heightmap --heightmap exact:costb
shot simulation 25 "$scene" --tab Simulation --simulate
printf '{"format": "inkstudio-scene", "version": 1, "objects": [{"id": "a", "kind": "cone"}]}' >"$tmp/bad.json"
shot load-error 4 "$tmp/bad.json"
shot 3d 12 "$scene" --tab 3D

# The Policy tab needs a checkpoint: a quick-profile policy trained for 150 iterations on one
# oracle demonstration of remove-obstacle (3 minutes on an idle 2-core machine, 19 at a load of
# 8; cached in BUILD_DIR/screenshots-policy, delete it to retrain).
export OMP_WAIT_POLICY=PASSIVE
inkctl="$build/app/inkctl/inkctl"
pol="$build/screenshots-policy"
if [ ! -f "$pol/run/checkpoint.inkckpt" ]; then
  rm -rf "$pol"
  "$inkctl" demos --task remove-obstacle --n 1 --out "$pol/demos" >/dev/null
  "$inkctl" train --data "$pol/demos/remove-obstacle" --out "$pol/run" \
    --profile quick --iters 150 --checkpoint-every 50 >/dev/null 2>&1
fi
shot policy 30 "$root/scenes/remove-obstacle.json" --tab Policy \
  --policy "$pol/run/checkpoint.inkckpt"

# The Training dock alone (tests/widgets/training_harness, 1000 x 900) on copies of
# results/quick-table (the remove-obstacle quick run's loss curves, and a live quick-profile
# training after a minute) and of the paper table's results (its Table tab scrolled to the end,
# all-in-one last, beside the paper).
harness="$build/tests/widgets/training_harness"
if [ -x "$harness" ]; then
  cp -r "$root/results/quick-table" "$tmp/quick-table"
  mkdir -p "$tmp/paper-table"
  cp -r "$root/results/paper-table/cells" "$root/results/paper-table/table.csv" \
    "$root/results/paper-table/table.md" "$tmp/paper-table/"
  shot_bin="$harness" shot_crop=1000x900+0+0 shot training 6 --folder "$tmp/quick-table"
  shot_bin="$harness" shot_crop=1000x900+0+0 shot_scroll=300,700 shot training-table 6 \
    --folder "$tmp/paper-table" --table
  rm -rf "$tmp/quick-table/runs/remove-obstacle_n1"
  shot_bin="$harness" shot_crop=1000x900+0+0 shot training-live 60 \
    --folder "$tmp/quick-table" --train
else
  echo "screenshots: $harness not built (cmake --build build --target training_harness)" >&2
fi
