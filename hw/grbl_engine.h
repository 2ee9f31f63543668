#pragma once
// The emulator's device model: a GRBL 1.1 controller (arm bridge, pump Arduino or stock GRBL)
// driven by bytes in and a clock, producing bytes out. Plain C++, deterministic: the caller
// supplies the time, so tests can run it in-process or on a pseudo-terminal (PtyEmulator).
//
// Rules kept from GRBL: 127 usable bytes of serial receive buffer (overflowing bytes are lost
// and counted), a planner queue of 15 motion blocks, exactly one ok/error:N per line, "ok"
// when queued, synchronising commands (M3/M5/G4/gripper/$H) wait for the planner to empty,
// real-time ? ! ~ 0x18 and GRBL 1.1h's extended real-time bytes 0x80-0xFF (taken out of the
// stream wherever they occur, even inside a comment: 0x84 safety door, 0x90-0x9D feed, rapid and
// spindle overrides; unknown ones dropped), comments stripped as GRBL's protocol.c does (a ')'
// ends a comment, so "(a(b))" leaves ")" behind: error:1), ALARM:N and error:9 lock-out until
// $X, Door / Hold / Sleep states, banner on reset.

#include <deque>
#include <limits>
#include <string>
#include <vector>

namespace ink::hw {

/// Whether GRBL empties its planner before it runs `line` (protocol_buffer_synchronize(): the
/// spindle M3/M4/M5, dwell G4, program end M2/M30, homing $H, and the arm bridge's M100-M102), so
/// that its ok also means every line before it has been executed, not only queued.
bool synchronising_line(const std::string& line);

/// Which device the emulator plays.
enum class EmulatorProfile {
  Arm,   ///< arm bridge: G0/G1 X Y Z F, M100 P<yaw>, M101/M102 gripper, $H
  Pump,  ///< pump Arduino: M3 S<rate>, M5, watchdog
  Grbl,  ///< stock GRBL 1.1: G0/G1/G4 X Y Z F, spindle M3 S/M5 drives the pump
};

/// Fault injection (line and reply numbers count from 1; 0 disables).
struct FaultOptions {
  long drop_reply = 0;        ///< never send the Nth ok/error reply
  long garble_reply = 0;      ///< send the Nth ok/error reply corrupted
  double reply_delay = 0;     ///< seconds added before every ok/error reply
  long disconnect_after = 0;  ///< hang up after receiving N lines
  long error_on_line = 0;     ///< answer line N with error:<error_code> instead of running it
  int error_code = 20;        ///< code used by error_on_line
  long alarm_on_line = 0;     ///< raise ALARM:1 (hard limit) when line N arrives
  long state_on_line = 0;     ///< enter `state_fault` when line N arrives (before running it)
  /// State entered by state_on_line: "door" (safety door opened: motion held, spindle off),
  /// "hold" (feed hold the host did not ask for, e.g. a pendant button), "sleep" ($SLP: motion
  /// and spindle off, nothing but a reset wakes it).
  std::string state_fault = "door";
};

/// Emulator configuration.
struct EngineOptions {
  EmulatorProfile profile = EmulatorProfile::Grbl;  ///< device played
  double time_scale = 1.0;   ///< real seconds per emulated second of motion (0 = instant)
  int rx_buffer = 128;       ///< GRBL's RX_BUFFER_SIZE (one byte less is usable)
  int planner_blocks = 16;   ///< GRBL's BLOCK_BUFFER_SIZE (one less is usable)
  double rapid_rate = 6000;  ///< G0 feed, mm/min
  double watchdog = 2.0;     ///< pump: seconds of host silence that stop pumping (0 = off)
  double boot_delay = 0.05;  ///< PtyEmulator: seconds from the port's open to the banner (an
                             ///< Uno's bootloader takes about 1.5 s)
  double wire_baud = 0;      ///< PtyEmulator: pace bytes like a UART at this rate, 10 bits a
                             ///< byte (115200 for an Uno); 0 = as fast as the pty goes
  /// The safety-door switch is open: the controller is in the Door state from every reset on,
  /// and '~' does not resume (GRBL 1.1h with a door switch wired).
  bool door_switch_open = false;
  FaultOptions faults;
};

/// Name of a profile ("arm", "pump", "grbl").
const char* to_string(EmulatorProfile p);

/// One emulated controller.
class GrblEngine {
 public:
  /// A powered-off engine; call reset() to boot it (banner).
  explicit GrblEngine(EngineOptions options);

  /// Power-on or soft reset at time `now`: clears buffers, prints the banner.
  void reset(double now);
  /// Bytes from the host arriving at `now`.
  void receive(const char* data, std::size_t size, double now);
  /// Runs motion, timers and line processing up to `now`.
  void advance(double now);
  /// Bytes for the host, in order (released replies only).
  std::string take_output(double now);
  /// Earliest time something will happen without input (infinity when nothing is pending).
  double next_event() const;

  /// Replaces the fault injection (e.g. the operator fixed the cable); counters keep running.
  void set_faults(const FaultOptions& faults) { o_.faults = faults; }
  /// True once a disconnect fault has fired (the transport should hang up).
  bool hung_up() const { return hung_up_; }
  /// Every line received (without the newline), in order.
  const std::vector<std::string>& received_lines() const { return received_; }
  /// Bytes lost because the host overflowed the receive buffer.
  long overflows() const { return overflows_; }
  /// Current pump/spindle rate (0 = off): the programmed S times the spindle override, 0 in the
  /// Door and Sleep states.
  int pump_rate() const;
  /// Machine state name as in status reports ("Idle", "Run", "Hold:1", "Alarm").
  std::string state() const;
  /// Machine position in mm.
  const double* position() const { return pos_; }
  /// Number of soft resets received.
  long resets() const { return resets_; }
  /// Overrides in percent as GRBL reports them in "Ov:feed,rapid,spindle".
  int feed_override() const { return feed_ovr_; }
  int rapid_override() const { return rapid_ovr_; }      ///< see feed_override()
  int spindle_override() const { return spindle_ovr_; }  ///< see feed_override()
  /// Extended real-time bytes (0x80-0xFF) received, in order.
  const std::string& extended_realtime() const { return extended_; }

 private:
  struct Block {
    double target[3];
    double duration;  ///< emulated seconds; dwell blocks keep the target
  };
  struct Pending {
    double release;
    std::string text;
  };
  enum class Run { Idle, Cycle, Hold };

  void realtime(char c, double now);
  void extended_realtime(unsigned char c);
  void enter_state_fault(const std::string& which);
  void process(double now);
  bool needs_sync(const std::string& line) const;
  std::string execute(const std::string& raw, double now);
  void reply(const std::string& text, double now, bool counted);
  void put(const std::string& text);
  std::string status() const;

  EngineOptions o_;
  std::string rx_;
  std::string out_;
  std::deque<Pending> pending_;
  std::deque<Block> planner_;
  double block_start_ = 0;  ///< time the head block started (cycle) or progress so far (hold)
  double block_done_ = 0;   ///< emulated seconds of the head block already executed
  double last_advance_ = 0;
  double busy_until_ = 0;  ///< a synchronous command (dwell, gripper, homing) runs until then
  bool busy_ = false;
  std::string busy_reply_;  ///< reply sent when it finishes
  double last_rx_ = 0;
  Run run_ = Run::Idle;
  bool alarm_ = false;
  bool door_ = false;   ///< safety door: motion held, spindle off until '~'
  bool sleep_ = false;  ///< sleep mode: only a reset wakes the controller
  bool hung_up_ = false;
  int feed_ovr_ = 100, rapid_ovr_ = 100, spindle_ovr_ = 100;
  std::string extended_;
  double pos_[3] = {0, 0, 0};
  double block_from_[3] = {0, 0, 0};
  double planned_[3] = {0, 0, 0};  ///< end of the last queued block (modal target base)
  double feed_ = 0;
  int motion_mode_ = 0;  ///< modal G0 / G1
  int spindle_ = 0;
  long lines_ = 0;
  long replies_ = 0;
  long overflows_ = 0;
  long resets_ = 0;
  std::vector<std::string> received_;
};

}  // namespace ink::hw
