#include "hw/grbl_reply.h"

#include <cctype>

namespace ink::hw {
namespace {

const std::string kHelp = "['$' for help]";

bool parse_code(const std::string& s, std::size_t from, int* code) {
  if (from >= s.size() || s.size() - from > 3) return false;
  int v = 0;
  for (std::size_t i = from; i < s.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    v = v * 10 + (s[i] - '0');
  }
  *code = v;
  return true;
}

}  // namespace

GrblReply GrblReply::parse(const std::string& line) {
  GrblReply r;
  std::string t = line;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  r.text = t;
  for (char c : t)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
      r.kind = Kind::Garbled;
      return r;
    }
  if (t.empty()) {
    r.kind = Kind::Empty;
  } else if (t == "ok") {
    r.kind = Kind::Ok;
  } else if (t.rfind("error:", 0) == 0) {
    r.kind = parse_code(t, 6, &r.code) ? Kind::Error : Kind::Garbled;
  } else if (t.rfind("ALARM:", 0) == 0) {
    r.kind = parse_code(t, 6, &r.code) ? Kind::Alarm : Kind::Garbled;
  } else if (t.front() == '<' && t.back() == '>' && t.size() > 2) {
    r.kind = Kind::Status;
    const auto bar = t.find('|');
    r.state = t.substr(1, (bar == std::string::npos ? t.size() - 1 : bar) - 1);
    for (char c : r.state)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != ':') r.kind = Kind::Garbled;
  } else if (t.front() == '[' && t.back() == ']') {
    r.kind = Kind::Message;
  } else if (t.size() > kHelp.size() &&
             t.compare(t.size() - kHelp.size(), kHelp.size(), kHelp) == 0) {
    r.kind = Kind::Banner;
  } else {
    r.kind = Kind::Garbled;
  }
  return r;
}

const char* to_string(GrblReply::Kind k) {
  switch (k) {
    case GrblReply::Kind::Ok:
      return "ok";
    case GrblReply::Kind::Error:
      return "error";
    case GrblReply::Kind::Alarm:
      return "alarm";
    case GrblReply::Kind::Status:
      return "status";
    case GrblReply::Kind::Message:
      return "message";
    case GrblReply::Kind::Banner:
      return "banner";
    case GrblReply::Kind::Empty:
      return "empty";
    case GrblReply::Kind::Garbled:
      return "garbled";
  }
  return "?";
}

}  // namespace ink::hw
