#include "core/util/resources.h"

#include <cstdlib>
#include <filesystem>

#ifndef INK_SOURCE_DIR
#define INK_SOURCE_DIR "."
#endif

namespace ink {
namespace {

namespace fs = std::filesystem;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string();
}

/// <exe>/../share/inkstudio/<sub> if it is a folder, else "".
std::string installed(const std::string& sub) {
  const std::string exe = executable_dir();
  if (exe.empty()) return {};
  std::error_code ec;
  const fs::path p = fs::path(exe).parent_path() / "share" / "inkstudio" / sub;
  return fs::is_directory(p, ec) ? p.lexically_normal().string() : std::string();
}

}  // namespace

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string resource_dir() {
  if (std::string e = env("INK_RESOURCE_DIR"); !e.empty()) return e;
  if (std::string i = installed("robots"); !i.empty()) return fs::path(i).parent_path().string();
  return std::string(INK_SOURCE_DIR) + "/resources";
}

std::string scene_dir() {
  if (std::string e = env("INK_SCENE_DIR"); !e.empty()) return e;
  if (std::string i = installed("scenes"); !i.empty()) return i;
  return std::string(INK_SOURCE_DIR) + "/scenes";
}

std::string state_dir() {
  if (std::string x = env("XDG_STATE_HOME"); !x.empty()) return x + "/inkstudio";
  if (std::string h = env("HOME"); !h.empty()) return h + "/.local/state/inkstudio";
  return (fs::temp_directory_path() / "inkstudio-state").string();  // no home at all
}

std::string session_log_dir() {
  return state_dir() + "/sessions";
}

std::string doc_dir() {
  if (std::string i = installed("docs"); !i.empty()) return i;
  return std::string(INK_SOURCE_DIR) + "/docs";
}

}  // namespace ink
