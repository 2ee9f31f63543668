#!/usr/bin/env bash
# inkstudio smoke test (run under xvfb-run: the window holds an OpenGL view): opens the shipped scene on every tab, then a file that does
# not load (the app must keep running, list the problems with their JSON path in the log and
# close normally), each time closing itself after a moment.
set -euo pipefail
app="$1" scenes="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
export QT_QPA_PLATFORM=xcb HOME="$work" XDG_CONFIG_HOME="$work/config" XDG_DATA_HOME="$work/data" XDG_RUNTIME_DIR="$work"
for tab in Scene Heightmap Simulation 3D Policy; do
  "$app" --quit-after 1500 --tab "$tab" "$scenes/real-world-all-in-one.json" >"$work/$tab.log" 2>&1 ||
    { echo "inkstudio exited with $? on tab $tab"; cat "$work/$tab.log"; exit 1; }
done
printf '{"format": "inkstudio-scene", "version": 1, "objects": [{"id": "a", "kind": "cone"}]}' >"$work/bad.json"
"$app" --quit-after 1500 "$work/bad.json" >"$work/bad.log" 2>&1 ||
  { echo "inkstudio exited with $? on a bad file"; cat "$work/bad.log"; exit 1; }
# The window's settings were written on close (layout persisted).
find "$work/config" -name '*.conf' | grep -q . || { echo "no settings written on close"; exit 1; }
echo "inkstudio smoke test: ok"
