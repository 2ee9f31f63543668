#include "core/learning/binary_file.h"

#include "core/util/error.h"
#include "core/util/json_text.h"

namespace ink::binfile {

std::string begin(const char (&magic)[8], std::uint32_t version, const nlohmann::json& header) {
  const std::string h = header.dump();
  std::string out(magic, sizeof magic);
  put<std::uint32_t>(&out, version);
  put<std::uint32_t>(&out, static_cast<std::uint32_t>(h.size()));
  out += h;
  return out;
}

Header read_header(const std::string& s, const std::string& path, const char (&magic)[8],
                   std::uint32_t max_version, const char* format, const char* what) {
  if (s.size() < sizeof magic || std::memcmp(s.data(), magic, sizeof magic))
    throw Error(path, "", std::string("not an InkStudio ") + what + " (bad magic)");
  std::size_t pos = sizeof magic;
  std::uint32_t hlen = 0;
  Header h;
  if (!get(s, &pos, &h.version) || !get(s, &pos, &hlen) || pos + hlen > s.size())
    throw Error(path, "header", "truncated file (" + std::to_string(s.size()) + " bytes)");
  if (h.version < 1 || h.version > max_version)
    throw Error(path, "version",
                "unsupported format version " + std::to_string(h.version) +
                    " (this build reads 1.." + std::to_string(max_version) + ")");
  const std::string bad = parse_json_text(s.substr(pos, hlen), &h.json);
  if (!bad.empty()) throw Error(path, "header", bad);
  if (!h.json.is_object() || h.json.value("format", "") != format)
    throw Error(path, "format", std::string("expected \"") + format + "\"");
  h.payload = pos + hlen;
  return h;
}

}  // namespace ink::binfile
