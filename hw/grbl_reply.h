#pragma once
// Classification of one line a GRBL 1.1 device sends (host side). Plain C++.

#include <string>

namespace ink::hw {

/// One received line, classified by the GRBL 1.1 rules.
struct GrblReply {
  enum class Kind {
    Ok,       ///< "ok": the oldest outstanding line was accepted
    Error,    ///< "error:N": the oldest outstanding line was rejected
    Alarm,    ///< "ALARM:N": uncounted, the controller is locked
    Status,   ///< "<State|...>" real-time status report
    Message,  ///< "[MSG:...]" and other "[...]" feedback
    Banner,  ///< startup banner ("Grbl 1.1h ['$' for help]" or a device's own "... ['$' for help]")
    Empty,   ///< blank line (GRBL sends "\r\n" pairs)
    Garbled,  ///< anything else: a protocol fault
  };
  Kind kind = Kind::Empty;  ///< classification
  int code = 0;             ///< error or alarm number
  std::string state;        ///< Status: "Idle", "Run", "Hold:0", "Alarm"... (before the first '|')
  std::string text;         ///< the line without "\r\n"

  /// Parses one line (with or without the line ending).
  static GrblReply parse(const std::string& line);
  /// Idle state in a status report.
  bool idle() const { return kind == Kind::Status && state == "Idle"; }
};

/// Name of a kind ("ok", "error", ...).
const char* to_string(GrblReply::Kind k);

}  // namespace ink::hw
