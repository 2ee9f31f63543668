#pragma once
// The folder layout of a results table run (`inkctl table --out OUT`, the Training dock's
// output folder): what is where, in one place, so the table, the dock and scripts agree.
//   OUT/demos/<task>/          the task's demonstrations (the n-demo cells use the first n)
//   OUT/runs/<task>_n<n>/      the training run on n of them (checkpoint.inkckpt, loss.csv)
//   OUT/cells/<task>_<row>.json  a finished cell (row: n<n>, oracle, noop or random)
//   OUT/table.md, OUT/table.csv  the table written from the cells

#include <string>

namespace ink {

std::string table_demos_dir(const std::string& out_dir, const std::string& task);
std::string table_run_dir(const std::string& out_dir, const std::string& task, int demos);
std::string table_cell_file(const std::string& out_dir, const std::string& task,
                            const std::string& row);

}  // namespace ink
