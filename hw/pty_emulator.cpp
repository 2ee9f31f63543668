#include "hw/pty_emulator.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>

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

PtyEmulator::~PtyEmulator() {
  stop();
}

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
  s.feed_override = engine_.feed_override();
  s.spindle_override = engine_.spindle_override();
  s.extended_realtime = engine_.extended_realtime();
  return s;
}

void PtyEmulator::serve() {
  struct Timed {
    char byte;
    double time;  ///< when its last bit has arrived
  };
  const double byte_time = options_.wire_baud > 0 ? 10.0 / options_.wire_baud : 0;
  std::deque<Timed> inbound;  // bytes on the wire towards the device
  std::string outbound;       // bytes on the wire towards the host
  double in_clock = 0, out_clock = 0;
  bool open = false;
  bool booting = false;  // the port was opened and the board has not printed its banner yet
  double boot_at = 0;
  char buf[4096];
  while (!stop_) {
    pollfd p{master_, POLLIN, 0};
    double wake = now() + 0.010;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      wake = std::min(wake, engine_.next_event());
    }
    if (booting) wake = std::min(wake, boot_at);
    if (!inbound.empty()) wake = std::min(wake, inbound.front().time);
    if (!outbound.empty()) wake = std::min(wake, out_clock + byte_time);
    const double dt = open ? std::max(0.0, wake - now()) : 0.0;
    timespec ts{static_cast<time_t>(dt), static_cast<long>((dt - static_cast<long>(dt)) * 1e9)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) break;
    if ((p.revents & POLLHUP) && !(p.revents & POLLIN)) {
      if (open) log(LogLevel::Info, "emulator: host closed " + slave_path_);
      // What the host did not read is lost, as on a real wire (on a pty master, TCOFLUSH drops
      // the bytes queued for the slave).
      if (open) ::tcflush(master_, TCOFLUSH);
      open = false;
      inbound.clear();
      outbound.clear();
      ::usleep(2000);  // nobody is listening: wait for the host to open the slave
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    if (!open) {
      open = true;
      make_raw(master_);
      ::tcflush(master_, TCOFLUSH);       // nothing from before this open may reach the new host
      booting = true;                     // like an Uno: opening the port resets the board, and the
      boot_at = t + options_.boot_delay;  // bootloader runs before the firmware says hello
    }
    if (booting && t >= boot_at) {
      booting = false;
      engine_.reset(t);
    }
    if (p.revents & POLLIN) {  // read what the host wrote, even when it has closed since
      ssize_t n = ::read(master_, buf, sizeof buf);
      if (booting) n = 0;  // bytes sent during the boot go to the bootloader, not the firmware
      if (byte_time <= 0 && n > 0) {  // unpaced: the whole chunk arrives now
        for (ssize_t i = 0; i < n; ++i)
          if (buf[i] == '?' || buf[i] == '!' || buf[i] == '~' || buf[i] == 0x18)
            realtime_.push_back({buf[i], t});
        engine_.receive(buf, static_cast<std::size_t>(n), t);
      }
      for (ssize_t i = 0; byte_time > 0 && i < n; ++i) {
        in_clock = std::max(in_clock, t) + byte_time;
        inbound.push_back({buf[i], in_clock});
      }
    }
    while (!inbound.empty() && inbound.front().time <= t) {
      const Timed b = inbound.front();
      inbound.pop_front();
      if (b.byte == '?' || b.byte == '!' || b.byte == '~' || b.byte == 0x18)
        realtime_.push_back({b.byte, b.time});
      engine_.receive(&b.byte, 1, b.time);
    }
    if (outbound.empty()) out_clock = t;
    outbound += engine_.take_output(t);
    if (p.revents & POLLHUP) {
      outbound.clear();  // the host has closed the port: replies go nowhere
    } else if (byte_time <= 0) {
      write_all(master_, outbound);
      outbound.clear();
    } else if (!outbound.empty()) {
      const auto due = static_cast<std::size_t>(std::max(0.0, (t - out_clock) / byte_time));
      const std::size_t k = std::min(due, outbound.size());
      if (k > 0) {
        write_all(master_, outbound.substr(0, k));
        outbound.erase(0, k);
        out_clock += static_cast<double>(k) * byte_time;
      }
    }
    if (engine_.hung_up()) {
      log(LogLevel::Info, "emulator: injected disconnect on " + slave_path_);
      ::close(master_);
      master_ = -1;
      break;
    }
  }
}

}  // namespace ink::hw
