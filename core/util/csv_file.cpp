#include "core/util/csv_file.h"

#include <cstdlib>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace ink {
namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

}  // namespace

void read_csv(const std::string& file, const std::string& header,
              const std::function<void(const std::vector<std::string>&, const std::string&)>& row) {
  std::istringstream is(read_file(file, std::size_t(1) << 28));
  const std::size_t fields = split_commas(header).size();
  std::string line;
  int n = 0;
  while (std::getline(is, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "line " + std::to_string(n);
    if (n == 1) {
      if (line != header) throw Error(file, where, "expected the header " + header);
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = split_commas(line);
    if (f.size() != fields)
      throw Error(file, where,
                  "expected " + std::to_string(fields) + " comma-separated values, found " +
                      std::to_string(f.size()));
    row(f, where);
  }
  if (n == 0) throw Error(file, "line 1", "empty file, expected the header " + header);
}

double csv_number(const std::string& file, const std::string& where, const char* name,
                  const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || !end || *end)
    throw Error(file, where, std::string(name) + ": not a number: " + text);
  return v;
}

}  // namespace ink
