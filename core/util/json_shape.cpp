#include "core/util/json_shape.h"

#include <algorithm>
#include <vector>

namespace ink {

JsonShape scan_json_shape(const std::string& text) {
  JsonShape out;
  std::vector<char> open;         // '{' or '[' per open container
  std::vector<std::size_t> keys;  // keys seen in each open container
  bool in_str = false, esc = false;
  for (char c : text) {
    if (in_str) {
      if (esc)
        esc = false;
      else if (c == '\\')
        esc = true;
      else if (c == '"')
        in_str = false;
    } else if (c == '"') {
      in_str = true;
    } else if (c == '{' || c == '[') {
      open.push_back(c);
      keys.push_back(0);
      out.depth = std::max(out.depth, static_cast<int>(open.size()));
    } else if ((c == '}' || c == ']') && !open.empty()) {
      open.pop_back();
      keys.pop_back();
    } else if (c == ':' && !open.empty() && open.back() == '{') {
      out.keys = std::max(out.keys, ++keys.back());
    }
  }
  return out;
}

}  // namespace ink
