#pragma once
// The small CSV files InkStudio writes (loss logs, results tables): a fixed header line, then
// rows of plain comma-separated values (no quoting). One reader, errors "file:line N: reason".

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ink {

/// Calls `row(fields, where)` for every non-empty line after the header (where = "line N").
/// Throws ink::Error(file, "line N", reason) when the file cannot be read or is empty, the
/// first line is not `header`, or a row has another number of fields than the header.
void read_csv(const std::string& file, const std::string& header,
              const std::function<void(const std::vector<std::string>& fields,
                                       const std::string& where)>& row);

/// A whole field as a number (nan and inf accepted); throws ink::Error(file, where,
/// "<name>: not a number: <text>") when it is empty or has trailing characters.
double csv_number(const std::string& file, const std::string& where, const char* name,
                  const std::string& text);

}  // namespace ink
