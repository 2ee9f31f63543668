#include "hw/pty_emulator.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include "core/util/error.h"
#include "core/util/log.h"

namespace ink::hw {
namespace {

void make_raw(int fd) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return;
  ::cfmakeraw(&t);
  ::tcsetattr(fd, TCSANOW, &t);
}

void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, 10);
        continue;
      }
      return;  // host gone: the bytes are lost, as on a real wire
    }
    off += static_cast<std::size_t>(n);
  }
}

}  // namespace

double PtyEmulator::now() {
  using namespace std::chrono;
  return duration_cast<duration<double>>(steady_clock::now().time_since_epoch()).count();
}

PtyEmulator::PtyEmulator(EngineOptions options) : options_(options), engine_(options) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
    throw Error("pty", "", std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0)
    throw Error("pty", "", std::string("ptsname failed: ") + std::strerror(errno));
  slave_path_ = name;
  make_raw(master_);
  // Open and close the slave once so the master reports POLLHUP until the host opens it.
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (s >= 0) ::close(s);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  thread_ = std::thread(&PtyEmulator::serve, this);
}

PtyEmulator::~PtyEmulator() { stop(); }

void PtyEmulator::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  if (master_ >= 0) ::close(master_);
  master_ = -1;
}

void PtyEmulator::set_faults(const FaultOptions& faults) {
  std::lock_guard<std::mutex> lock(mutex_);
  engine_.set_faults(faults);
}

EmulatorStats PtyEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  EmulatorStats s;
  s.lines = engine_.received_lines();
  s.realtime = realtime_;
  s.overflows = engine_.overflows();
  s.resets = engine_.resets();
  s.pump_rate = engine_.pump_rate();
  s.hung_up = engine_.hung_up();
  s.state = engine_.state();
  return s;
}

void PtyEmulator::serve() {
  bool open = false;
  char buf[4096];
  while (!stop_) {
    pollfd p{master_, POLLIN, 0};
    int timeout_ms = 10;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double dt = engine_.next_event() - now();
      if (dt < 0.010) timeout_ms = std::max(0, static_cast<int>(dt * 1000.0));
    }
    const int r = ::poll(&p, 1, open ? timeout_ms : 0);
    if (r < 0 && errno != EINTR) break;
    if ((p.revents & POLLHUP) && !(p.revents & POLLIN)) {
      if (open) log(LogLevel::Info, "emulator: host closed " + slave_path_);
      open = false;
      ::usleep(2000);  // nobody is listening: wait for the host to open the slave
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    if (!open) {
      open = true;
      make_raw(master_);
      engine_.reset(t);  // like an Uno: opening the port resets the board
    }
    if (p.revents & POLLIN) {  // read what the host wrote, even when it has closed since
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n > 0) {
        for (ssize_t i = 0; i < n; ++i)
          if (buf[i] == '?' || buf[i] == '!' || buf[i] == '~' || buf[i] == 0x18)
            realtime_.push_back({buf[i], t});
        engine_.receive(buf, static_cast<std::size_t>(n), t);
      }
    }
    const std::string out = engine_.take_output(t);
    if (!out.empty()) write_all(master_, out);
    if (engine_.hung_up()) {
      log(LogLevel::Info, "emulator: injected disconnect on " + slave_path_);
      ::close(master_);
      master_ = -1;
      break;
    }
  }
}

}  // namespace ink::hw
