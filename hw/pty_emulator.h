#pragma once
// Runs a GrblEngine on a pseudo-terminal (posix_openpt): the host opens slave_path() like a
// serial port. Like an Uno (DTR reset), the engine resets and prints its banner each time the
// slave side is opened. A disconnect fault closes the master, which the host sees as a hang-up.

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hw/grbl_engine.h"

namespace ink::hw {

/// A byte the emulator received out of band, with its arrival time (steady clock seconds).
struct RealtimeEvent {
  char byte;    ///< ?, !, ~ or 0x18
  double time;  ///< steady-clock seconds (PtyEmulator::now())
};

/// What a test or the CLI can read about a running emulator.
struct EmulatorStats {
  std::vector<std::string> lines;       ///< every line received, in order
  std::vector<RealtimeEvent> realtime;  ///< ? ! ~ 0x18 as they arrived
  long overflows = 0;                   ///< bytes lost to a full receive buffer
  long resets = 0;                      ///< soft resets received
  int pump_rate = 0;                    ///< pump / spindle S now
  bool hung_up = false;                 ///< a disconnect fault fired
  std::string state;                    ///< "Idle", "Run", "Alarm"...
  int feed_override = 100;              ///< percent, as in GRBL's "Ov:" field
  int spindle_override = 100;           ///< percent
  std::string extended_realtime;        ///< bytes above 0x7F received (real-time commands)
};

/// An emulated device on a pseudo-terminal, served by a background thread.
class PtyEmulator {
 public:
  /// Creates the pty and starts serving. Throws ink::Error if no pty can be opened.
  explicit PtyEmulator(EngineOptions options);
  /// Stops serving and closes the pty.
  ~PtyEmulator();
  PtyEmulator(const PtyEmulator&) = delete;
  PtyEmulator& operator=(const PtyEmulator&) = delete;

  /// Path of the slave side ("/dev/pts/N").
  const std::string& slave_path() const { return slave_path_; }
  /// A consistent snapshot of the engine's state.
  EmulatorStats stats() const;
  /// Replaces the engine's fault injection.
  void set_faults(const FaultOptions& faults);
  /// Stops serving and closes the pty.
  void stop();
  /// Seconds on the steady clock (the time base of RealtimeEvent).
  static double now();

 private:
  void serve();
  EngineOptions options_;
  GrblEngine engine_;
  std::string slave_path_;
  int master_ = -1;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<RealtimeEvent> realtime_;
  std::thread thread_;
};

}  // namespace ink::hw
