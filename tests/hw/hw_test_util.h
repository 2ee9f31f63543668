#pragma once
// Helpers shared by the pty-based hw tests.

#include <QSerialPort>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "core/program/drawing_plan.h"
#include "core/program/machine_program.h"
#include "hw/program_streamer.h"
#include "hw/pty_emulator.h"
#include "hw/serial_port.h"
#include "hw/session_log.h"

namespace inktest {

/// A plan of the same stroke twice (20 mm/s, flow 0.25) on the empty table.
inline ink::DrawingPlan two_strokes(std::vector<ink::Vec3> points) {
  ink::DrawingPlan plan;
  plan.scene = ink::make_empty_scene(false);
  ink::PlanStep st;
  st.kind = ink::PlanStep::Kind::Stroke;
  st.stroke.speed = 0.02;
  st.stroke.flow = 0.25;
  st.stroke.points = std::move(points);
  plan.steps = {st, st};
  return plan;
}

/// Emulator options for a profile, motion time scaled by `scale` (0 = instant).
inline ink::hw::EngineOptions engine(ink::hw::EmulatorProfile p, double scale) {
  ink::hw::EngineOptions o;
  o.profile = p;
  o.time_scale = scale;
  return o;
}

/// Streamer options with short polls and timeouts, so fault tests finish quickly.
inline ink::hw::StreamerOptions fast_options() {
  ink::hw::StreamerOptions o;
  o.status_poll_ms = 20;
  o.ack_timeout_ms = 400;
  o.arm.banner_timeout_ms = 1000;
  o.pump.banner_timeout_ms = 1000;
  return o;
}

/// Opens a serial port (a pty slave here) by path at 115200 8N1 (the app's and inkctl's
/// open_serial()); null on failure.
inline std::unique_ptr<QSerialPort> open_port(const std::string& path) {
  return ink::hw::open_serial(path, 115200, nullptr);
}

/// One parsed session-log record.
struct LogRecord {
  std::string stamp, device;
  char dir = '?';
  std::string bytes;  ///< unescaped
};

/// Reads a session log back.
inline std::vector<LogRecord> read_log(const std::string& path) {
  std::vector<LogRecord> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    LogRecord r;
    const auto a = line.find(' ');
    const auto b = line.find(' ', a + 1);
    if (a == std::string::npos || b == std::string::npos || b + 2 >= line.size() + 1) continue;
    r.stamp = line.substr(0, a);
    r.device = line.substr(a + 1, b - a - 1);
    r.dir = line[b + 1];
    r.bytes = b + 3 <= line.size() ? ink::hw::SessionLog::unescape(line.substr(b + 3)) : "";
    out.push_back(r);
  }
  return out;
}

/// Polls `done` (every millisecond, at most `seconds`) for bytes already written to a pty to be
/// taken in by the emulator's thread. True once it holds.
template <class Pred>
bool eventually(Pred done, double seconds = 2.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// A fresh temporary file path for this test. The files are removed when the test program
/// exits with every test passed (kept for a look otherwise).
inline std::string temp_path(const std::string& name) {
  // The process id keeps two test runs at once (two checkouts, ctest -j) from sharing files.
  const std::string p = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::remove(p.c_str());
  static std::vector<std::string>* made = [] {
    static std::vector<std::string> list;
    std::atexit([] {
      if (!::testing::UnitTest::GetInstance()->Passed()) return;
      for (const std::string& f : list) std::remove(f.c_str());
    });
    return &list;
  }();
  made->push_back(p);
  return p;
}

}  // namespace inktest
