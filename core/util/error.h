#pragma once
// Errors raised at file and configuration boundaries ("file:field: reason").

#include <cstdio>
#include <stdexcept>
#include <string>

namespace ink {

/// `text` with control characters escaped (\n, \r, \t, \xNN for the others and DEL), so that a
/// message built from file content (an id with a newline in it) stays on one line.
inline std::string escape_control(const std::string& text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n') {
      s += "\\n";
    } else if (c == '\r') {
      s += "\\r";
    } else if (c == '\t') {
      s += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", u);
      s += b;
    } else {
      s += c;
    }
  }
  return s;
}

/// An error in a file or a configuration. what() reads "file:field: reason", one line (control
/// characters escaped).
class Error : public std::runtime_error {
 public:
  /// One finding.
  Error(std::string file, std::string field, std::string reason)
      : std::runtime_error(compose(file, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }      ///< the file (may be empty: "<memory>")
  const std::string& field() const { return field_; }    ///< JSON path of the (first) finding
  const std::string& reason() const { return reason_; }  ///< why, of the (first) finding

  /// "file:field: reason" on one line; "<memory>" for an empty file, no ":field" when empty.
  static std::string compose(const std::string& f, const std::string& k, const std::string& r) {
    std::string s = f.empty() ? "<memory>" : escape_control(f);
    if (!k.empty()) s += ":" + escape_control(k);
    return s + ": " + escape_control(r);
  }

 protected:
  /// An error listing several findings: what() is `message` (one composed line per finding),
  /// field() and reason() are those of the first.
  Error(std::string file, std::string field, std::string reason, const std::string& message)
      : std::runtime_error(message),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

 private:
  std::string file_, field_, reason_;
};

}  // namespace ink
