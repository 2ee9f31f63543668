#pragma once
// Raw JSON text checked and parsed the same way by every file reader (scene, plan), with
// reasons in our own words: a file must be clean UTF-8 JSON to its last byte (nlohmann's lexer
// stops at a NUL byte and would ignore whatever follows it), and no library message text (like
// "[json.exception.out_of_range.406] ...") reaches the user.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace ink {

/// "line L, column C" of byte offset `offset` (0-based) in `text` (lines and columns from 1).
std::string text_position(const std::string& text, std::size_t offset);

/// Why `text` is not clean UTF-8 text, or "" when it is: a NUL byte, a byte sequence that is not
/// well-formed UTF-8 (overlong forms, surrogates and code points above U+10FFFF included). The
/// reason names the byte's position.
std::string utf8_problem(const std::string& text);

/// Parses `text` into `out`. Returns "" on success, else a one-line reason: utf8_problem(), or
/// "parse error at line L, column C (not valid JSON)", "parse error: the text ends inside the
/// JSON", "number overflow: 1e400 is too large for a double".
template <class Json>
std::string parse_json_text(const std::string& text, Json* out) {
  const std::string bad = utf8_problem(text);
  if (!bad.empty()) return bad;
  try {
    *out = Json::parse(text);
    return "";
  } catch (const nlohmann::json::parse_error& e) {
    if (e.byte >= text.size() + 1) return "parse error: the text ends inside the JSON";
    return "parse error at " + text_position(text, e.byte > 0 ? e.byte - 1 : 0) +
           " (not valid JSON)";
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number literal beyond the range of a double; name the literal, not the library.
    const std::string w = e.what();
    const auto a = w.find('\''), b = w.rfind('\'');
    const std::string lit = a != std::string::npos && b > a ? w.substr(a + 1, b - a - 1) : "";
    return "number overflow: " + (lit.size() <= 40 ? lit + " " : std::string("a number ")) +
           "is too large for a double (at most about 1.8e308)";
  } catch (const nlohmann::json::exception&) {
    return "parse error (not valid JSON)";
  }
}

}  // namespace ink
