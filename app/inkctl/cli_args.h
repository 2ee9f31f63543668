#pragma once
// Small command-line helpers shared by the inkctl sub-commands.

#include <cstring>

namespace inkctl {

/// True when the arguments ask for help (--help or -h anywhere).
inline bool wants_help(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return true;
  return false;
}

}  // namespace inkctl
