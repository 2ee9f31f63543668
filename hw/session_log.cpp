#include "hw/session_log.h"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "core/util/error.h"
#include "core/util/version.h"

namespace ink::hw {

SessionLog::SessionLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(path, "", std::string("cannot open session log: ") + std::strerror(errno));
  note("host", "inkstudio " + version_string());  // which build wrote what follows
}

SessionLog::~SessionLog() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

std::string SessionLog::escape(const std::string& bytes) {
  std::string s;
  s.reserve(bytes.size() + 8);
  for (unsigned char c : bytes) {
    if (c == '\n')
      s += "\\n";
    else if (c == '\r')
      s += "\\r";
    else if (c == '\\')
      s += "\\\\";
    else if (c < 0x20 || c > 0x7e) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      s += b;
    } else {
      s += static_cast<char>(c);
    }
  }
  return s;
}

std::string SessionLog::unescape(const std::string& t) {
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '\\' || i + 1 >= t.size()) {
      s += t[i];
      continue;
    }
    const char n = t[++i];
    if (n == 'n')
      s += '\n';
    else if (n == 'r')
      s += '\r';
    else if (n == 'x' && i + 2 < t.size()) {
      s += static_cast<char>(std::strtol(t.substr(i + 1, 2).c_str(), nullptr, 16));
      i += 2;
    } else {
      s += n;
    }
  }
  return s;
}

void SessionLog::record(const std::string& device, char dir, const std::string& payload) {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const std::time_t secs = system_clock::to_time_t(now);
  const long us =
      static_cast<long>(duration_cast<microseconds>(now.time_since_epoch()).count() % 1000000);
  std::tm tm{};
  ::gmtime_r(&secs, &tm);
  char stamp[48];
  std::snprintf(stamp, sizeof stamp, "%04d-%02d-%02dT%02d:%02d:%02d.%06ldZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, us);
  std::string rec = std::string(stamp) + " " + device + " " + dir + " " + payload + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  const char* p = rec.data();
  std::size_t left = rec.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // a full disk must not stop an E-STOP; nothing else to do here
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void SessionLog::sent(const std::string& device, const std::string& bytes) {
  record(device, '>', escape(bytes));
}
void SessionLog::received(const std::string& device, const std::string& bytes) {
  record(device, '<', escape(bytes));
}
void SessionLog::note(const std::string& device, const std::string& text) {
  record(device, '#', escape(text));
}
void SessionLog::sync() {
  std::lock_guard<std::mutex> lock(mutex_);
  ::fsync(fd_);
}

}  // namespace ink::hw
