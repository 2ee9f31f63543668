#pragma once
// Where InkStudio's shipped files are: the robot (URDF and meshes), the scenes and the docs.
// An installed copy keeps them in PREFIX/share/inkstudio/{robots,scenes,docs} beside
// PREFIX/bin/; a run from the build tree uses the source tree. Found relative to the running
// executable, so a relocated install (the prefix copied elsewhere) works.

#include <string>

namespace ink {

/// The folder holding robots/: $INK_RESOURCE_DIR when set, else <exe>/../share/inkstudio when
/// it holds robots/ (an install), else the source tree's resources/.
std::string resource_dir();
/// The shipped scenes: $INK_SCENE_DIR when set, else <exe>/../share/inkstudio/scenes when it
/// exists, else the source tree's scenes/.
std::string scene_dir();
/// The documentation: <exe>/../share/inkstudio/docs when it exists, else the source tree's
/// docs/.
std::string doc_dir();
/// The user's state folder for InkStudio: $XDG_STATE_HOME/inkstudio, else
/// $HOME/.local/state/inkstudio (not created here).
std::string state_dir();
/// Where session logs go by default: state_dir()/sessions (kept across reboots, unlike a
/// temporary folder).
std::string session_log_dir();
/// The folder of the running executable ("" if unknown).
std::string executable_dir();

}  // namespace ink
