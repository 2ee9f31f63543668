#include "core/learning/table_layout.h"

namespace ink {

std::string table_demos_dir(const std::string& out_dir, const std::string& task) {
  return out_dir + "/demos/" + task;
}

std::string table_run_dir(const std::string& out_dir, const std::string& task, int demos) {
  return out_dir + "/runs/" + task + "_n" + std::to_string(demos);
}

std::string table_cell_file(const std::string& out_dir, const std::string& task,
                            const std::string& row) {
  return out_dir + "/cells/" + task + "_" + row + ".json";
}

}  // namespace ink
