#!/usr/bin/env bash
# The installed InkStudio runs from anywhere: install into a temporary prefix, move the prefix
# (a relocated install), then from another working directory plan and simulate a shipped scene
# (the robot must come from the installed share/inkstudio), start the app offscreen, and build
# the Debian package and check its files and dependencies.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
build="$1"
SRC="$2"
. "$(dirname "$0")/cli_test_lib.sh"

cmake --install "$build" --prefix "$tmp/p0" >"$tmp/install.log" 2>&1; check "cmake --install" 0 $?
mv "$tmp/p0" "$tmp/prefix"; P="$tmp/prefix"
for f in bin/inkctl bin/inkstudio share/inkstudio/robots/j2n6s200/j2n6s200.urdf \
         share/inkstudio/scenes/real-world-all-in-one.json share/inkstudio/docs/learning.md \
         share/applications/io.github.inkstudio.InkStudio.desktop \
         share/icons/hicolor/scalable/apps/io.github.inkstudio.InkStudio.svg \
         share/metainfo/io.github.inkstudio.InkStudio.metainfo.xml share/doc/inkstudio/LICENSE; do
  [ -s "$P/$f" ]; check "installed $f" 0 $?
done
mkdir -p "$tmp/elsewhere" && cd "$tmp/elsewhere" || exit 1
"$P/bin/inkctl" --version >"$tmp/o" 2>&1; check "inkctl --version" 0 $?
contains "version and commit" "$tmp/o" "inkctl 0."
"$P/bin/inkctl" plan "$P/share/inkstudio/scenes/real-world-all-in-one.json" --oracle >"$tmp/o" 2>&1
check "installed inkctl plan" 0 $?
contains "plan total" "$tmp/o" "total reward"
"$P/bin/inkctl" sim --scene "$P/share/inkstudio/scenes/remove-obstacle.json" --out "$tmp/sim" \
  >"$tmp/o" 2>&1; check "installed inkctl sim" 0 $?
contains "the installed robot" "$tmp/sim/summary.json" "\"urdf\": \"$P/share/inkstudio/robots/j2n6s200/j2n6s200.urdf\""
# The window holds the 3D view (OpenGL): on Xvfb with Mesa's software GL, like the app's
# own smoke test; the shipped scene it opens by default must come from the install.
xvfb-run -a -s "-screen 0 1600x1000x24" env QT_QPA_PLATFORM=xcb LIBGL_ALWAYS_SOFTWARE=1 \
  "$P/bin/inkstudio" --quit-after 3000 >"$tmp/o" 2>&1
check "installed inkstudio starts and closes" 0 $?
QT_QPA_PLATFORM=offscreen "$P/bin/inkstudio" --version >"$tmp/o" 2>&1; check "inkstudio --version" 0 $?
contains "app version" "$tmp/o" "(commit "
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$P/share/applications/io.github.inkstudio.InkStudio.desktop" >"$tmp/o" 2>&1
  check "desktop-file-validate" 0 $?
fi
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net "$P/share/metainfo/io.github.inkstudio.InkStudio.metainfo.xml" \
    >"$tmp/o" 2>&1; check "appstreamcli validate" 0 $?
fi

# The Debian package: built in a copy of the build's CPack config, its files and Depends.
cd "$build" || exit 1
cpack -G DEB -B "$tmp/deb" >"$tmp/cpack.log" 2>&1; check "cpack -G DEB" 0 $?
deb=$(ls "$tmp"/deb/inkstudio_*.deb 2>/dev/null | head -1)
[ -n "$deb" ]; check "inkstudio_*.deb written" 0 $?
dpkg-deb -c "$deb" >"$tmp/files" 2>&1
for f in ./usr/bin/inkstudio ./usr/bin/inkctl ./usr/share/inkstudio/robots/j2n6s200/j2n6s200.urdf \
         ./usr/share/applications/io.github.inkstudio.InkStudio.desktop ./usr/share/doc/inkstudio/LICENSE; do
  contains "package holds $f" "$tmp/files" "$f"
done
dpkg-deb -f "$deb" Depends >"$tmp/depends" 2>&1
contains "Depends from shlibdeps: Qt" "$tmp/depends" "libqt6widgets6"
contains "Depends from shlibdeps: LibTorch" "$tmp/depends" "libtorch"
exit $fail
