#pragma once
// Session log: every byte sent to and received from each device, timestamped, one record per
// line. Each record is one write(2) to a file opened O_APPEND, so a crash of the process loses
// nothing already logged; sync() (called on faults and at the end) flushes it to the disk.
//
// Record: "<UTC ISO 8601 with microseconds> <device> <dir> <bytes>\n", dir ">" sent, "<"
// received, "#" note. Bytes are escaped: \n \r \\ and \xNN for anything not printable ASCII.

#include <mutex>
#include <string>

namespace ink::hw {

/// Append-only, crash-surviving log of a streaming session.
class SessionLog {
 public:
  /// Opens (creating or appending to) `path` and notes the build ("host # inkstudio 0.1.0
  /// (commit ...)"). Throws ink::Error on failure.
  explicit SessionLog(const std::string& path);
  /// Flushes (fsync) and closes.
  ~SessionLog();
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;

  /// Logs bytes sent to `device`.
  void sent(const std::string& device, const std::string& bytes);
  /// Logs bytes received from `device` (normally one line with its line ending).
  void received(const std::string& device, const std::string& bytes);
  /// Logs a note (fault, state change) for `device`.
  void note(const std::string& device, const std::string& text);
  /// Flushes to stable storage (fsync).
  void sync();
  /// The file's path.
  const std::string& path() const { return path_; }

  /// Escapes bytes the way records store them.
  static std::string escape(const std::string& bytes);
  /// Undoes escape().
  static std::string unescape(const std::string& text);

 private:
  void record(const std::string& device, char dir, const std::string& payload);
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace ink::hw
