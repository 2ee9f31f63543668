#pragma once
// Streams a MachineProgram to the rig: the arm (or one stock GRBL controller) and the pump,
// coordinated so the pump switches only at stroke boundaries, after the arm reports Idle at the
// stroke's start or end. Any fault (timeout, disconnect, garbled reply, error:N, ALARM, an
// unexpected reset) stops the stream, forces the pump off (M5 then soft reset) and reports the
// line a resume starts from (after the operator confirms): GRBL acknowledges a motion line when
// it is queued, so that is the first line not known to have been executed, or, when the ink was
// on there, the start of its stroke (StreamReport::resume_line).
// E-STOP: feed hold + soft reset to the arm, M5 + soft reset to the pump, within 100 ms.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/program/machine_program.h"
#include "core/util/progress.h"
#include "hw/grbl_channel.h"

namespace ink::hw {

/// Why a stream ended.
enum class StreamStatus { Done, Fault, Cancelled, EStopped, Refused };

/// The fault behind StreamStatus::Fault (or Refused).
enum class FaultKind {
  None,
  Timeout,
  Disconnect,
  Garbled,
  DeviceError,
  Alarm,
  UnexpectedReset,
  HashMismatch,
  Handshake,
  UnsafeLine,  ///< a program line outside the GRBL whitelist (ink::grbl_line_problem)
  State,       ///< the controller reported Door, Hold (not asked for), Alarm, Sleep...
};

/// Outcome of run().
struct StreamReport {
  StreamStatus status = StreamStatus::Done;  ///< how it ended
  FaultKind fault = FaultKind::None;         ///< what went wrong, if anything
  std::string device;                        ///< device that faulted
  std::string message;                       ///< human-readable reason
  long last_acked = -1;  ///< every program line up to this index was acknowledged, in order
  /// Every program line up to this index was executed, not only queued: known from the ok of a
  /// synchronising line (synchronising_line(): M3, M5, G4, the gripper...), of a pump line (the
  /// arm is Idle before any), or an Idle report with nothing outstanding.
  long last_done = -1;
  /// Where a resume starts: last_done + 1, or, when the pump was on before that line (inside a
  /// stroke), the first line of its plan step, so the stroke is traced again from its start
  /// with the pump off until its own M3 (resuming mid-stroke would send the arm with ink on
  /// straight from wherever the queue had taken it back to that line, or skip what was
  /// queued but never drawn). -1 until run() sets it.
  long resume_line = -1;
  long lines_sent = 0;  ///< program lines written during this run
  double seconds = 0;   ///< duration of the run

  /// Index of the line a resume starts from.
  long resume_from() const { return resume_line >= 0 ? resume_line : last_done + 1; }
};

/// Banners each profile accepts (ChannelOptions::banner_prefix, docs/hardware.md): the arm needs
/// the bridge's vendor codes; the pump's M3 S / M5 / $X are plain GRBL, so a stock GRBL board is
/// a pump too; the single-controller rig is a stock GRBL board.
constexpr const char* kArmBanners = "InkArm";
constexpr const char* kPumpBanners = "InkPump|Grbl";  ///< see kArmBanners
constexpr const char* kGrblBanners = "Grbl";          ///< see kArmBanners

/// Settings of a streamer.
struct StreamerOptions {
  /// The arm (or the single GRBL controller) and the pump.
  ChannelOptions arm{"arm", StreamMode::CharacterCounting, 127, 2500, ""};
  ChannelOptions pump{"pump", StreamMode::SendResponse, 127, 2500, ""};
  int ack_timeout_ms = 5000;     ///< device silent (or Idle) with lines outstanding this long
  int idle_timeout_ms = 600000;  ///< longest wait for the arm to reach Idle
  int status_poll_ms = 100;      ///< '?' period while waiting or streaming
  int pump_keepalive_ms = 500;   ///< '?' to the pump while it pumps (its watchdog is 2 s)
  /// connect() clears an alarm it finds with $X (the operator confirmed, `inkctl send --unlock`)
  /// instead of refusing.
  bool unlock_alarm = false;
};

/// Name of a status / fault ("done", "timeout"...).
const char* to_string(StreamStatus s);
/// Name of a fault kind.
const char* to_string(FaultKind f);

/// Drives one or two devices. Create, connect() and run() in the thread that owns the devices;
/// request_estop() may be called from any thread.
class ProgramStreamer {
 public:
  /// `pump` is null for a single-controller (RigProfile::Grbl) rig. `log` may be null.
  ProgramStreamer(QIODevice* arm, QIODevice* pump, StreamerOptions options, SessionLog* log);

  /// Waits for the banners of both devices and asks each for its state. False with a reason when
  /// one does not answer, is the wrong device, reports Door, Sleep, Hold or Check, or is in alarm
  /// (GRBL stays in alarm after a fault, an E-STOP or Ctrl-C during motion) and unlock_alarm is
  /// off: alarmed() is true then, and unlock() clears it once the operator has confirmed.
  bool connect(std::string* error);
  /// True when connect() found a device in alarm and it has not been unlocked.
  bool alarmed() const { return !alarmed_.empty(); }
  /// Sends $X to every device connect() found in alarm and checks it left the alarm. False with
  /// a reason when it did not.
  bool unlock(std::string* error);
  /// Streams program lines [from, end). Refuses (StreamStatus::Refused) unless
  /// program.plan_hash equals `approved_hash` and every line passes ink::grbl_line_problem()
  /// (nothing is sent then). A run after a fault or E-STOP (or with from > 0)
  /// is a resume: both devices are settled after their reset and unlocked ($X), the modal state
  /// (G21 G90, the feed rate) and the pump state at `from` are restored, then lines continue from
  /// `from`; no line before `from` is sent again.
  StreamReport run(const MachineProgram& program, const std::string& approved_hash, long from = 0,
                   const CancelToken* cancel = nullptr, const ProgressFn& progress = {});
  /// Asks a running (or the next) run() to E-STOP. Thread-safe.
  void request_estop();
  /// The operator holds the feed (a GUI's Pause sends '!'; Resume sends '~' and clears it):
  /// while set, a Hold state is expected rather than a fault. After the clear, Hold stays
  /// expected until the controller first reports another state (status reports sent before
  /// it got the '~' still say Hold), for at most ack_timeout_ms: a controller that stays in
  /// Hold after a resume is a fault. Thread-safe.
  void set_operator_hold(bool held);
  /// E-STOP now, from the owning thread.
  void estop();
  /// After a stop (E-STOP, fault, Abort) reset the devices: waits for each connected device's
  /// banner and asks it for its state (each channel's state() then holds it). False with the
  /// first device that did not answer ("arm: ...") when one did not; every device is asked.
  bool settle_and_query(std::string* error);
  /// The state the arm (or the single controller) / the pump last reported to this streamer.
  const std::string& state(Device device) const {
    return device == Device::Pump ? pump_.state() : arm_.state();
  }

  /// Per-line progress: called by run(), in its thread, with StreamReport::last_acked and
  /// last_done whenever either advances (and once at the start).
  using LineProgressFn = std::function<void(long last_acked, long last_done)>;
  void set_line_progress(LineProgressFn fn) { line_progress_ = std::move(fn); }

 private:
  class Run;  // one run(): its state and phases (program_streamer.cpp)
  void safe_stop(const std::string& why);
  bool restore(const MachineProgram& program, long from, StreamReport* report);
  bool roundtrip(GrblChannel& ch, const std::string& line, StreamReport* report);

  GrblChannel arm_;
  GrblChannel pump_;
  bool has_pump_;
  StreamerOptions o_;
  SessionLog* log_;
  std::atomic<bool> estop_{false};
  enum HoldState : int { kNoHold, kHeld, kResuming };
  std::atomic<int> operator_hold_{kNoHold};
  bool needs_restore_ = false;  ///< the devices were stopped by a reset: restore before streaming
  std::vector<GrblChannel*> alarmed_;  ///< devices connect() found in alarm
  LineProgressFn line_progress_;
};

}  // namespace ink::hw
