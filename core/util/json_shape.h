#pragma once
// A scan of raw JSON text, before any parser sees it, so pathological files are refused
// cheaply: deep nesting (a parsed tree's destruction recurses) and objects with very many keys
// (ordered objects insert in linear time, so parsing them is quadratic).

#include <cstddef>
#include <string>

namespace ink {

/// Deepest nesting and most keys in any one object of a JSON text. A key is a ':' outside
/// strings directly inside an object; the text need not be valid JSON.
struct JsonShape {
  int depth = 0;
  std::size_t keys = 0;
};

/// Scans `text` in one pass.
JsonShape scan_json_shape(const std::string& text);

}  // namespace ink
