#pragma once
// The connected rig's device I/O (QtCore + SerialPort, no widgets): the serial ports of the
// arm and the pump (or of one stock GRBL board), the thread they live in, the raw consoles,
// status polling, the E-STOP sequence and the stream of an approved program through
// ProgramStreamer. The app's Hardware dock is only its UI; `inkctl send` shares open_serial()
// and ProgramStreamer.
//
// What the session says about a device comes from the device: its state and position from its
// own status reports, polled every 250 ms while idle and asked for right after every stop
// (E-STOP, Abort, fault), reset, reconnect and resume; its console text from its replies.
// One thread serves both devices because the streamer coordinates them line by line (the pump
// switches only when the arm reports Idle); estop(), hold() and cancel() are thread-safe and
// act within milliseconds while a stream runs.

#include <QObject>
#include <QString>
#include <memory>
#include <string>

#include "core/program/machine_program.h"
#include "core/program/plan_builder.h"
#include "hw/program_streamer.h"

class QThread;

namespace ink::hw {

class DeviceWorker;

/// One status report of a device.
struct DeviceStatus {
  QString state;                   ///< "Idle", "Run", "Hold:0", "Alarm"... (before the first '|')
  bool has_position = false;       ///< the report had MPos (or WPos) fields
  double position[3] = {0, 0, 0};  ///< machine position, mm
};

/// Whether a state means the device is moving or may move on its own (Run, Jog, Home, Hold:N,
/// Door while parking): Esc stops the rig then.
bool is_motion_state(const QString& state);

/// The rig's serial devices and their stream (see the file comment).
class DeviceSession : public QObject {
  Q_OBJECT

 public:
  /// Starts the device thread; nothing is open.
  explicit DeviceSession(QObject* parent = nullptr);
  /// E-STOPs a running stream, closes every device and stops the thread.
  ~DeviceSession() override;

  /// Folder for the session logs (one log per session: from the first open to the last close).
  void setLogDir(const QString& dir);
  /// Timeouts and streaming modes; the banners to accept follow the rig.
  void setStreamerOptions(const StreamerOptions& options);
  /// The rig profile; ignored (false) while a device is open or opening.
  bool setRig(RigProfile rig);
  RigProfile rig() const { return rig_; }

  /// Opens a device's port at `baud` and waits for its banner and first status report
  /// (asynchronous: opened() reports the outcome).
  void open(Device device, const QString& path, int baud);
  /// Closes a device's port (a running stream is cancelled first).
  void close(Device device, const QString& why);
  /// Closes every device, and waits until they are closed.
  void closeAll(const QString& why);
  bool isOpen(Device device) const { return open_[int(device)]; }
  bool isOpening(Device device) const { return opening_[int(device)]; }
  /// Every device the rig needs is open.
  bool rigOpen() const;
  /// Some device is open.
  bool anyOpen() const { return open_[0] || open_[1]; }
  /// The last status a device reported (state empty before any, or after it closed).
  const DeviceStatus& status(Device device) const { return status_[int(device)]; }
  /// The banner a device printed when it was opened.
  const QString& banner(Device device) const { return banner_[int(device)]; }
  /// A stream runs, or a device reports motion (is_motion_state()).
  bool inMotion() const;
  bool isStreaming() const { return streaming_; }
  /// Path of the session log (empty before the first open).
  const QString& logPath() const { return log_path_; }

  /// Sends one raw console line to an open device (ignored while streaming). A lone ?, !, ~ or
  /// 0x18 goes out as GRBL's real-time byte.
  void console(Device device, const QString& line);
  /// Streams program lines [from, end) (asynchronous: progress() while it runs, then
  /// streamFinished()). ProgramStreamer::run() refuses a program whose plan hash is not
  /// `approved_hash` or with a line outside the GRBL whitelist.
  void stream(const MachineProgram& program, const std::string& approved_hash, long from);
  /// E-STOP now: feed hold and soft reset to the arm, M5 and soft reset to the pump; a running
  /// stream ends EStopped. Then each device's state is asked for. Thread-safe.
  void estop();
  /// Feed hold ('!', held) or cycle resume ('~') to every open device; a running stream expects
  /// the Hold. Thread-safe.
  void hold(bool held);
  /// Stops a running stream (pump off, both devices reset). Thread-safe.
  void cancel();

 signals:
  /// A device opened (`ok`; `message` is its banner) or failed to (`message` says why).
  void opened(ink::Device device, bool ok, const QString& message);
  /// A device closed (by the operator, a hang-up or a failed stream).
  void closed(ink::Device device, const QString& why);
  /// A device's status report.
  void statusChanged(ink::Device device, const ink::hw::DeviceStatus& status);
  /// A line a device sent that is not a status report (console output).
  void consoleText(ink::Device device, const QString& text);
  /// Stream progress: lines [0, acked) acknowledged, [0, done) known executed, of `total`.
  void progress(long acked, long done, long total);
  /// The streamed program known executed: lines [0, lines) (never fewer than before within a
  /// program and its resumes; all of them when it ends Done), and the moment of the program's
  /// motion (plan_motion()'s clock, seconds) when the last of them has run. For views that
  /// follow the rig, such as the 3D preview.
  void executed(long lines, double seconds);
  /// A stream ended.
  void streamFinished(const ink::hw::StreamReport& report);
  /// An E-STOP went out while no stream ran.
  void estopped();
  /// The session log started (first open).
  void logStarted(const QString& path);

 private:
  void setExecuted(long lines);

  RigProfile rig_ = RigProfile::ArmAndPump;
  StreamerOptions options_;
  QString log_dir_;
  QString log_path_;
  bool open_[2] = {false, false};
  bool opening_[2] = {false, false};
  bool streaming_ = false;
  std::vector<MotionKey> motion_;  ///< plan_motion() of the program streamed last
  std::string motionHash_;         ///< its plan hash
  long lines_ = 0, executed_ = 0;  ///< its length, and the lines known executed
  DeviceStatus status_[2];
  QString banner_[2];
  QThread* thread_ = nullptr;
  DeviceWorker* worker_ = nullptr;
};

}  // namespace ink::hw

Q_DECLARE_METATYPE(ink::Device)
Q_DECLARE_METATYPE(ink::hw::DeviceStatus)
Q_DECLARE_METATYPE(ink::hw::StreamReport)
Q_DECLARE_METATYPE(ink::MachineProgram)
Q_DECLARE_METATYPE(ink::hw::StreamerOptions)
