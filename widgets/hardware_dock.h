#pragma once
// Hardware dock: the UI of the rig's hw::DeviceSession (DESIGN.md "Hardware protocol",
// docs/hardware.md). Ports (QSerialPortInfo list plus a free path), baud, rig profile,
// Connect/Disconnect per device, each device's state and position as its status reports give
// them, a raw console per device; "Start emulator" runs hw's GRBL emulator in-process on
// pseudo-terminals. Send (after a confirmation naming the plan, its hash, the devices and the
// expected duration) streams with progress, Pause (feed hold), Resume, Abort; a fault shows what
// happened and offers Resume from the first line not known executed, after confirmation.
// E-STOP: the big button and Shift+Esc always; Esc while something is sent or a device reports
// motion (elsewhere Esc does what it does in the widget that has the focus).

#include <QDockWidget>
#include <QElapsedTimer>
#include <memory>
#include <optional>

#include "core/program/drawing_plan.h"
#include "core/program/machine_program.h"
#include "core/program/plan_builder.h"
#include "hw/device_session.h"
#include "hw/grbl_engine.h"
#include "hw/program_streamer.h"

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace ink::hw {
class PtyEmulator;
}

namespace ink::widgets {

/// How "Start emulator" sets up the emulated devices.
struct EmulatorSettings {
  double time_scale = 1.0;     ///< real seconds per emulated second of motion (0 = instant)
  ink::hw::FaultOptions arm;   ///< fault injection of the arm (or the single GRBL)
  ink::hw::FaultOptions pump;  ///< fault injection of the pump
};

/// The hardware dock (a QDockWidget, object name "HardwareDock").
class HardwareDock : public QDockWidget {
  Q_OBJECT

 public:
  /// Starts the device session; nothing is connected.
  explicit HardwareDock(QWidget* parent = nullptr);
  /// E-STOPs a running stream, disconnects, stops the emulators and the device thread.
  ~HardwareDock() override;

  /// Folder for the session logs (default: <temp>/inkstudio-sessions).
  void setSessionLogDir(const QString& dir);
  /// Streamer settings (timeouts, streaming mode); the banner prefixes follow the rig.
  void setStreamerOptions(const ink::hw::StreamerOptions& options);
  /// The rig profile (only while nothing is connected).
  void setRig(ink::RigProfile rig);
  ink::RigProfile rig() const { return rig_; }

  /// Starts the emulated devices of the rig on pseudo-terminals and fills in their paths.
  /// Returns false (with a message) when no pty can be opened.
  bool startEmulator(const EmulatorSettings& settings);
  /// Stops the emulated devices (disconnecting first).
  void stopEmulator();
  /// The running emulator of a device, or null (for tests and dry runs).
  ink::hw::PtyEmulator* emulator(ink::Device device) const;

  /// Port path field of a device.
  void setPortPath(ink::Device device, const QString& path);
  /// Connects one device (asynchronous; connectedChanged() reports the outcome).
  void connectDevice(ink::Device device);
  /// Disconnects one device.
  void disconnectDevice(ink::Device device);
  /// True when the device's port is open and its banner was seen.
  bool isConnected(ink::Device device) const { return session_->isOpen(device); }
  /// True when every device the rig needs is connected.
  bool rigConnected() const { return session_->rigOpen(); }
  /// True while a stream runs.
  bool isStreaming() const { return streaming_; }
  /// The state shown for a device (its last status report).
  QString stateText(ink::Device device) const;
  /// The session behind the dock.
  ink::hw::DeviceSession* session() const { return session_; }
  /// Whether the stream is held by Pause (until Resume).
  bool isPaused() const { return paused_; }
  /// The progress bar's value (lines known executed, never lower over a resume) and text.
  int progressValue() const;
  QString progressText() const;
  /// The session log view's text (for tests).
  QString logViewText() const;
  /// Whether Send (from line 0) is possible now; `why` gets the reason when not. While a
  /// stopped stream can be resumed, only the resume (or "Start over") is offered.
  bool canSend(QString* why = nullptr) const;
  /// The last stream's report (status Done after a full stream).
  const std::optional<ink::hw::StreamReport>& lastReport() const { return lastReport_; }
  /// The program line a resume would start from, or -1 when none is offered.
  long resumeLine() const { return resumeFrom_; }
  /// Path of the current session log (empty before the first connect).
  QString sessionLogPath() const;

  /// Actions for the main window's Device menu. The E-STOP action (Shift+Esc) stops whenever a
  /// device is connected; escAction() is Esc, enabled only while a stream runs or a device
  /// reports motion (is_motion_state()), so that Esc elsewhere keeps its usual meaning.
  QAction* estopAction() const { return estopAction_; }
  QAction* escAction() const { return escAction_; }
  QAction* sendAction() const { return sendAction_; }
  QAction* startEmulatorAction() const { return emulatorAction_; }
  QAction* connectAction() const { return connectAction_; }

 public slots:
  /// The plan dock's verdict (connect PlanDock::planForSendChanged). The dock checks the
  /// approval hash and the validation for its rig itself as well.
  void setPlanForSend(const ink::DrawingPlan& plan, bool sendable, const QString& reason);
  /// Connects every device of the rig.
  void connectAll();
  /// Disconnects every device.
  void disconnectAll();
  /// Streams the plan from line 0 (enabled only when canSend()); `confirmed` false asks the
  /// operator first (plan, hash, devices, expected duration, how to stop).
  void send(bool confirmed = false);
  /// Feed hold (!) to the devices / cycle resume (~).
  void pause();
  void resume();
  /// Stops the stream (pump off, both devices reset).
  void abort();
  /// E-STOP: feed hold + reset to the arm, M5 + reset to the pump, now.
  void estop();
  /// Resumes from resumeLine(); `confirmed` false asks the operator first.
  void resumeFromFault(bool confirmed = false);
  /// Sends one raw console line to a device (when not streaming).
  void sendConsole(ink::Device device, const QString& line);

 signals:
  /// The rig profile changed (connect to PlanDock::setRig).
  void rigChanged(ink::RigProfile rig);
  /// A device connected (true) or disconnected (false); `message` says why on failure.
  void connectedChanged(ink::Device device, bool connected, const QString& message);
  /// A stream started.
  void streamStarted(long from, long total);
  /// A stream ended.
  void streamFinished(const ink::hw::StreamReport& report);
  /// A line for the log dock / status bar.
  void message(const QString& text);

 protected:
  /// Up/Down in a console input walk its history.
  bool eventFilter(QObject* obj, QEvent* ev) override;

 private:
  struct DeviceUi;
  DeviceUi& ui(ink::Device d);
  const DeviceUi& ui(ink::Device d) const;
  void buildUi();
  QGroupBox* buildDevice(ink::Device d);
  void refreshPorts();
  void updateEnabled();
  void startStream(long from);
  void onProgress(long acked, long done, long total);
  void updateProgressText();
  void onFinished(const ink::hw::StreamReport& report);
  void onOpened(ink::Device device, bool ok, const QString& message);
  void onStatus(ink::Device device, const ink::hw::DeviceStatus& status);
  void tailSessionLog();
  /// The Send confirmation's text.
  QString sendSummary() const;
  void updateFaultUi();
  /// Why neither Send nor a resume is possible now (empty: both are).
  QString blocker() const;

  ink::RigProfile rig_ = ink::RigProfile::ArmAndPump;
  ink::hw::StreamerOptions streamerOptions_;
  QString logDir_;
  ink::DrawingPlan plan_;
  bool planSendable_ = false;
  QString planReason_;
  ink::MachineProgram program_;
  QString programProblem_;
  bool streaming_ = false;
  bool paused_ = false;
  std::optional<ink::hw::StreamReport> lastReport_;
  long resumeFrom_ = -1;
  long streamFrom_ = 0;
  long acked_ = 0;  ///< lines acknowledged in this program's streams
  long done_ = 0;   ///< lines known executed (the bar; kept over a resume)
  QElapsedTimer streamClock_;
  std::unique_ptr<ink::hw::PtyEmulator> emulators_[2];
  ink::hw::DeviceSession* session_ = nullptr;

  std::unique_ptr<DeviceUi> ui_[2];
  QComboBox* rigCombo_ = nullptr;
  QDoubleSpinBox* timeScale_ = nullptr;
  QComboBox* faultDevice_ = nullptr;
  QComboBox* faultKind_ = nullptr;
  QSpinBox* faultN_ = nullptr;
  QPushButton* emulatorButton_ = nullptr;
  QPushButton* connectAll_ = nullptr;
  QPushButton* sendButton_ = nullptr;
  QPushButton* pauseButton_ = nullptr;
  QPushButton* resumeButton_ = nullptr;
  QPushButton* abortButton_ = nullptr;
  QPushButton* estopButton_ = nullptr;
  QLabel* sendReason_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* progressLabel_ = nullptr;
  QLabel* faultLabel_ = nullptr;
  QPushButton* resumeFaultButton_ = nullptr;
  QPushButton* startOverButton_ = nullptr;
  QLabel* logPathLabel_ = nullptr;
  QPlainTextEdit* logView_ = nullptr;
  QTimer* logTimer_ = nullptr;
  qint64 logOffset_ = 0;
  bool logFollow_ = true;  ///< the log view shows its end (until the operator scrolls up)
  QAction* estopAction_ = nullptr;
  QAction* escAction_ = nullptr;
  const QEvent* lastEsc_ = nullptr;  ///< Esc in a modal dialog: the event last acted on
  quint64 lastEscTime_ = 0;
  QAction* sendAction_ = nullptr;
  QAction* emulatorAction_ = nullptr;
  QAction* connectAction_ = nullptr;
};

}  // namespace ink::widgets
