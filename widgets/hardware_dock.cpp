#include "widgets/hardware_dock.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFontDatabase>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSerialPortInfo>
#include <QSpinBox>
#include <QTabWidget>
#include <QTextCursor>
#include <QTimer>
#include <QVBoxLayout>

#include "core/program/gcode_writer.h"
#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/program/program_export.h"
#include "core/util/error.h"
#include "core/util/resources.h"
#include "hw/pty_emulator.h"

namespace ink::widgets {

namespace {

const char* device_name(int d) {
  return d == 0 ? "arm" : "pump";
}

/// "x, y, z mm" of a status report's position, or empty.
QString position_text(const ink::hw::DeviceStatus& s) {
  if (!s.has_position) return {};
  return QString("%1, %2, %3 mm")
      .arg(s.position[0], 0, 'f', 3)
      .arg(s.position[1], 0, 'f', 3)
      .arg(s.position[2], 0, 'f', 3);
}

}  // namespace

/// Widgets of one device.
struct HardwareDock::DeviceUi {
  QGroupBox* group = nullptr;
  QComboBox* port = nullptr;
  QPushButton* refresh = nullptr;
  QComboBox* baud = nullptr;
  QPushButton* connect = nullptr;
  QLabel* state = nullptr;
  QLabel* pos = nullptr;
  QPlainTextEdit* console = nullptr;
  QLineEdit* input = nullptr;
  QStringList history;
  int history_at = 0;
};

HardwareDock::DeviceUi& HardwareDock::ui(ink::Device d) {
  return *ui_[int(d)];
}
const HardwareDock::DeviceUi& HardwareDock::ui(ink::Device d) const {
  return *ui_[int(d)];
}

HardwareDock::HardwareDock(QWidget* parent) : QDockWidget(tr("Hardware"), parent) {
  setObjectName("HardwareDock");
  session_ = new ink::hw::DeviceSession(this);
  session_->setLogDir(QString::fromStdString(ink::session_log_dir()));
  ui_[0] = std::make_unique<DeviceUi>();
  ui_[1] = std::make_unique<DeviceUi>();
  buildUi();

  connect(session_, &ink::hw::DeviceSession::logStarted, this, [this](const QString& path) {
    logOffset_ = 0;
    logFollow_ = true;
    logView_->clear();
    logPathLabel_->setText(tr("Session log: %1").arg(path));
  });
  connect(session_, &ink::hw::DeviceSession::opened, this, &HardwareDock::onOpened);
  connect(session_, &ink::hw::DeviceSession::closed, this,
          [this](ink::Device d, const QString& why) {
            ui(d).state->setText(tr("not connected"));
            ui(d).state->setStyleSheet({});
            ui(d).pos->clear();
            emit connectedChanged(d, false, why);
            updateEnabled();
          });
  connect(session_, &ink::hw::DeviceSession::statusChanged, this, &HardwareDock::onStatus);
  connect(
      session_, &ink::hw::DeviceSession::consoleText, this,
      [this](ink::Device d, const QString& text) { ui(d).console->appendPlainText("< " + text); });
  connect(session_, &ink::hw::DeviceSession::progress, this, &HardwareDock::onProgress);
  connect(session_, &ink::hw::DeviceSession::streamFinished, this, &HardwareDock::onFinished);
  connect(session_, &ink::hw::DeviceSession::estopped, this,
          [this] { emit message(tr("E-STOP sent to the connected devices")); });
  logTimer_ = new QTimer(this);
  logTimer_->setInterval(200);
  connect(logTimer_, &QTimer::timeout, this, &HardwareDock::tailSessionLog);
  logTimer_->start();
  // Lines that arrived while the dock was hidden (e.g. tabbed behind another dock) are laid
  // out lazily: show the end when it comes back.
  connect(this, &QDockWidget::visibilityChanged, this, [this](bool visible) {
    if (!visible || !logFollow_) return;
    QTimer::singleShot(0, logView_, [v = logView_] {
      v->verticalScrollBar()->setValue(v->verticalScrollBar()->maximum());
      v->horizontalScrollBar()->setValue(0);
    });
  });
  refreshPorts();
  updateEnabled();
}

HardwareDock::~HardwareDock() {
  qApp->removeEventFilter(this);
  session_->closeAll(tr("the app closes"));
  for (auto& e : emulators_) e.reset();
}

void HardwareDock::buildUi() {
  // E-STOP and the stream's buttons and progress stay at the top whatever the dock's height;
  // the rest (fault banner, rig, emulator, devices, logs) scrolls below them.
  auto* outer = new QWidget(this);
  auto* top = new QVBoxLayout(outer);
  top->setContentsMargins(4, 4, 4, 0);
  auto* scroll = new QScrollArea(outer);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* body = new QWidget(scroll);
  auto* v = new QVBoxLayout(body);

  estopButton_ = new QPushButton(tr("E-STOP  (Shift+Esc)"), outer);
  estopButton_->setMinimumHeight(56);
  estopButton_->setStyleSheet(
      "QPushButton{background:#c62828;color:white;font-size:20px;font-weight:bold;"
      "border:3px solid #7f0000;border-radius:6px;} QPushButton:pressed{background:#7f0000;}");
  estopButton_->setToolTip(
      tr("Feed hold + reset to the arm, pump off + reset to the pump.\n"
         "Shift+Esc always; Esc while a stream runs or a device moves."));
  top->addWidget(estopButton_);
  estopAction_ = new QAction(tr("E-STOP"), this);
  estopAction_->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_Escape));
  estopAction_->setShortcutContext(Qt::ApplicationShortcut);
  estopAction_->setToolTip(estopButton_->toolTip());
  addAction(estopAction_);
  // Esc stops what moves; while nothing moves the action is disabled and Esc goes to the
  // focused widget (clearing a selection, closing a dialog).
  escAction_ = new QAction(tr("E-STOP (Esc while moving)"), this);
  escAction_->setShortcut(QKeySequence(Qt::Key_Escape));
  escAction_->setShortcutContext(Qt::ApplicationShortcut);
  addAction(escAction_);
  connect(escAction_, &QAction::triggered, this, &HardwareDock::estop);
  qApp->installEventFilter(this);  // inside modal dialogs too (see eventFilter)
  connect(estopAction_, &QAction::triggered, this, &HardwareDock::estop);
  connect(estopButton_, &QPushButton::clicked, this, &HardwareDock::estop);

  auto* rig_row = new QHBoxLayout;
  rigCombo_ = new QComboBox(body);
  rigCombo_->addItem(tr("arm + pump (two ports)"), int(ink::RigProfile::ArmAndPump));
  rigCombo_->addItem(tr("single GRBL (pump on spindle)"), int(ink::RigProfile::Grbl));
  connect(rigCombo_, &QComboBox::currentIndexChanged, this,
          [this](int) { setRig(static_cast<ink::RigProfile>(rigCombo_->currentData().toInt())); });
  connectAll_ = new QPushButton(tr("Connect all"), body);
  connect(connectAll_, &QPushButton::clicked, this, [this] {
    if (session_->anyOpen())
      disconnectAll();
    else
      connectAll();
  });
  connectAction_ = new QAction(tr("Connect devices"), this);
  connect(connectAction_, &QAction::triggered, this, &HardwareDock::connectAll);
  rig_row->addWidget(new QLabel(tr("Rig:"), body));
  rig_row->addWidget(rigCombo_, 1);
  rig_row->addWidget(connectAll_);
  v->addLayout(rig_row);

  auto* emu = new QGroupBox(tr("Emulator (dry run on pseudo-terminals)"), body);
  auto* ef = new QVBoxLayout(emu);
  timeScale_ = new QDoubleSpinBox(emu);
  timeScale_->setRange(0, 10);
  timeScale_->setDecimals(2);
  timeScale_->setSingleStep(0.1);
  timeScale_->setValue(1.0);
  timeScale_->setToolTip(tr("Real seconds per emulated second of motion (0 = instant)"));
  faultDevice_ = new QComboBox(emu);
  faultDevice_->addItems({tr("arm"), tr("pump")});
  faultKind_ = new QComboBox(emu);
  faultKind_->addItems({tr("no fault"), tr("error on line"), tr("alarm on line"), tr("drop reply"),
                        tr("garble reply"), tr("disconnect after")});
  faultN_ = new QSpinBox(emu);
  faultN_->setRange(1, 1000000);
  faultN_->setValue(20);
  faultN_->setToolTip(tr("Line (or reply) number the fault hits, counted from 1 on that device"));
  emulatorButton_ = new QPushButton(tr("Start emulator"), emu);
  emulatorAction_ = new QAction(tr("Start emulator"), this);
  connect(emulatorAction_, &QAction::triggered, emulatorButton_, &QPushButton::click);
  connect(emulatorButton_, &QPushButton::clicked, this, [this] {
    if (emulators_[0]) {
      stopEmulator();
      return;
    }
    EmulatorSettings s;
    s.time_scale = timeScale_->value();
    ink::hw::FaultOptions& f = faultDevice_->currentIndex() == 0 ? s.arm : s.pump;
    const long n = faultN_->value();
    switch (faultKind_->currentIndex()) {
      case 1:
        f.error_on_line = n;
        break;
      case 2:
        f.alarm_on_line = n;
        break;
      case 3:
        f.drop_reply = n;
        break;
      case 4:
        f.garble_reply = n;
        break;
      case 5:
        f.disconnect_after = n;
        break;
      default:
        break;
    }
    startEmulator(s);
  });
  auto* r1 = new QHBoxLayout;
  r1->addWidget(new QLabel(tr("Time scale:"), emu));
  r1->addWidget(timeScale_);
  r1->addStretch();
  r1->addWidget(emulatorButton_);
  auto* r2 = new QHBoxLayout;
  r2->addWidget(new QLabel(tr("Inject:"), emu));
  r2->addWidget(faultKind_, 1);
  r2->addWidget(new QLabel(tr("on"), emu));
  r2->addWidget(faultDevice_);
  r2->addWidget(new QLabel(tr("N ="), emu));
  r2->addWidget(faultN_);
  ef->addLayout(r1);
  ef->addLayout(r2);
  v->addWidget(emu);

  v->addWidget(buildDevice(ink::Device::Arm));
  v->addWidget(buildDevice(ink::Device::Pump));

  auto* sg = new QGroupBox(tr("Stream the approved plan"), outer);
  auto* sv = new QVBoxLayout(sg);
  auto* br = new QHBoxLayout;
  sendButton_ = new QPushButton(tr("Send"), sg);
  sendButton_->setStyleSheet("QPushButton:enabled{font-weight:bold;}");
  pauseButton_ = new QPushButton(tr("Pause"), sg);
  pauseButton_->setToolTip(tr("Feed hold (!) to the arm and the pump"));
  resumeButton_ = new QPushButton(tr("Resume"), sg);
  resumeButton_->setToolTip(tr("Cycle resume (~)"));
  abortButton_ = new QPushButton(tr("Abort"), sg);
  abortButton_->setToolTip(tr("Stop the stream: pump off, both devices reset"));
  sendAction_ = new QAction(tr("Send plan"), this);
  connect(sendAction_, &QAction::triggered, this, [this] { send(false); });
  connect(sendButton_, &QPushButton::clicked, this, [this] { send(false); });
  connect(pauseButton_, &QPushButton::clicked, this, &HardwareDock::pause);
  connect(resumeButton_, &QPushButton::clicked, this, &HardwareDock::resume);
  connect(abortButton_, &QPushButton::clicked, this, &HardwareDock::abort);
  for (QPushButton* b : {sendButton_, pauseButton_, resumeButton_, abortButton_}) br->addWidget(b);
  sv->addLayout(br);
  sendReason_ = new QLabel(sg);
  sendReason_->setWordWrap(true);
  sendReason_->setStyleSheet("color:#664d03;");
  sv->addWidget(sendReason_);
  progress_ = new QProgressBar(sg);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  sv->addWidget(progress_);
  progressLabel_ = new QLabel(sg);
  progressLabel_->setWordWrap(true);
  sv->addWidget(progressLabel_);
  top->addWidget(sg);
  auto* fault_box = new QWidget(body);
  auto* fv = new QVBoxLayout(fault_box);
  fv->setContentsMargins(0, 0, 0, 0);
  faultLabel_ = new QLabel(fault_box);
  faultLabel_->setWordWrap(true);
  faultLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  faultLabel_->setStyleSheet("background:#f8d7da;color:#842029;padding:4px;");
  faultLabel_->hide();
  fv->addWidget(faultLabel_);
  resumeFaultButton_ = new QPushButton(fault_box);
  resumeFaultButton_->hide();
  connect(resumeFaultButton_, &QPushButton::clicked, this, [this] { resumeFromFault(false); });
  startOverButton_ = new QPushButton(tr("Start over"), fault_box);
  startOverButton_->setToolTip(
      tr("Forget the stopped stream: Send then starts from line 0 (check the rig first)"));
  startOverButton_->hide();
  connect(startOverButton_, &QPushButton::clicked, this, [this] {
    resumeFrom_ = -1;
    updateFaultUi();
    updateEnabled();
  });
  auto* fr = new QHBoxLayout;
  fr->addWidget(resumeFaultButton_, 1);
  fr->addWidget(startOverButton_);
  fv->addLayout(fr);
  v->insertWidget(0, fault_box);

  auto* tabs = new QTabWidget(body);
  auto* logw = new QWidget(tabs);
  auto* lv = new QVBoxLayout(logw);
  lv->setContentsMargins(0, 0, 0, 0);
  logPathLabel_ = new QLabel(tr("Session log: (starts with the first connection)"), logw);
  logPathLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  logPathLabel_->setWordWrap(true);
  logView_ = new QPlainTextEdit(logw);
  logView_->setReadOnly(true);
  logView_->setMaximumBlockCount(5000);
  logView_->setLineWrapMode(QPlainTextEdit::NoWrap);
  logView_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  // Following the end stops when the operator scrolls up and resumes at the bottom; a layout
  // change (the view shrinking when a banner appears) does neither.
  connect(logView_->verticalScrollBar(), &QAbstractSlider::actionTriggered, this, [this](int) {
    QTimer::singleShot(0, this, [this] {
      const QScrollBar* bar = logView_->verticalScrollBar();
      logFollow_ = bar->value() >= bar->maximum() - 2;
    });
  });
  lv->addWidget(logPathLabel_);
  lv->addWidget(logView_);
  tabs->addTab(logw, tr("Session log"));
  for (int d = 0; d < 2; ++d) {
    auto* w = new QWidget(tabs);
    auto* cv = new QVBoxLayout(w);
    cv->setContentsMargins(0, 0, 0, 0);
    DeviceUi& u = *ui_[d];
    u.console = new QPlainTextEdit(w);
    u.console->setReadOnly(true);
    u.console->setMaximumBlockCount(2000);
    u.console->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    u.input = new QLineEdit(w);
    u.input->setPlaceholderText(tr("raw line, e.g. $X or ?  (Up/Down: history)"));
    u.input->installEventFilter(this);
    connect(u.input, &QLineEdit::returnPressed, this, [this, d] {
      DeviceUi& x = *ui_[d];
      const QString line = x.input->text();
      if (line.isEmpty()) return;
      x.history << line;
      x.history_at = x.history.size();
      x.input->clear();
      sendConsole(ink::Device(d), line);
    });
    cv->addWidget(u.console);
    cv->addWidget(u.input);
    tabs->addTab(w, d == 0 ? tr("Arm console") : tr("Pump console"));
  }
  tabs->setMinimumHeight(180);
  v->addWidget(tabs, 1);
  scroll->setWidget(body);
  top->addWidget(scroll, 1);
  setWidget(outer);
}

QGroupBox* HardwareDock::buildDevice(ink::Device d) {
  DeviceUi& u = ui(d);
  u.group = new QGroupBox(d == ink::Device::Arm ? tr("Arm") : tr("Pump"));
  auto* g = new QVBoxLayout(u.group);
  auto* row = new QHBoxLayout;
  u.port = new QComboBox(u.group);
  u.port->setEditable(true);
  u.port->setMinimumContentsLength(14);
  u.port->setToolTip(tr("Serial port; pseudo-terminals (/dev/pts/N) can be typed in"));
  u.refresh = new QPushButton(tr("Refresh"), u.group);
  u.refresh->setToolTip(tr("List the serial ports again"));
  connect(u.refresh, &QPushButton::clicked, this, &HardwareDock::refreshPorts);
  u.baud = new QComboBox(u.group);
  for (int b : {115200, 57600, 250000, 9600}) u.baud->addItem(QString::number(b), b);
  u.connect = new QPushButton(tr("Connect"), u.group);
  connect(u.connect, &QPushButton::clicked, this, [this, d] {
    if (isConnected(d))
      disconnectDevice(d);
    else
      connectDevice(d);
  });
  row->addWidget(u.port, 1);
  row->addWidget(u.refresh);
  row->addWidget(u.baud);
  row->addWidget(u.connect);
  g->addLayout(row);
  auto* st = new QHBoxLayout;
  u.state = new QLabel(tr("not connected"), u.group);
  u.state->setMinimumWidth(90);
  u.pos = new QLabel(u.group);
  u.pos->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  st->addWidget(new QLabel(tr("State:"), u.group));
  st->addWidget(u.state);
  st->addWidget(u.pos, 1);
  g->addLayout(st);
  return u.group;
}

void HardwareDock::refreshPorts() {
  for (int d = 0; d < 2; ++d) {
    QComboBox* c = ui_[d]->port;
    const QString keep = c->currentText();
    c->clear();
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts()) {
      const QString desc = info.description().isEmpty() ? QString() : " - " + info.description();
      c->addItem(info.systemLocation() + desc, info.systemLocation());
    }
    c->setEditText(keep);
  }
}

void HardwareDock::setSessionLogDir(const QString& dir) {
  session_->setLogDir(dir);
}

void HardwareDock::setStreamerOptions(const ink::hw::StreamerOptions& options) {
  session_->setStreamerOptions(options);
}

void HardwareDock::setRig(ink::RigProfile rig) {
  if (!session_->setRig(rig)) {
    rigCombo_->setCurrentIndex(rigCombo_->findData(int(rig_)));
    return;
  }
  const bool changed = rig != rig_;
  rig_ = rig;
  rigCombo_->setCurrentIndex(rigCombo_->findData(int(rig)));
  ui_[0]->group->setTitle(rig == ink::RigProfile::Grbl ? tr("GRBL controller") : tr("Arm"));
  ui_[1]->group->setVisible(rig == ink::RigProfile::ArmAndPump);
  if (changed) {
    setPlanForSend(plan_, planSendable_, planReason_);
    emit rigChanged(rig);
  }
}

bool HardwareDock::startEmulator(const EmulatorSettings& s) {
  stopEmulator();
  try {
    ink::hw::EngineOptions arm;
    arm.profile = rig_ == ink::RigProfile::Grbl ? ink::hw::EmulatorProfile::Grbl
                                                : ink::hw::EmulatorProfile::Arm;
    arm.time_scale = s.time_scale;
    arm.faults = s.arm;
    emulators_[0] = std::make_unique<ink::hw::PtyEmulator>(arm);
    if (rig_ == ink::RigProfile::ArmAndPump) {
      ink::hw::EngineOptions pump;
      pump.profile = ink::hw::EmulatorProfile::Pump;
      pump.time_scale = s.time_scale;
      pump.faults = s.pump;
      emulators_[1] = std::make_unique<ink::hw::PtyEmulator>(pump);
    }
  } catch (const ink::Error& e) {
    emulators_[0].reset();
    emit message(tr("Start emulator: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  for (int d = 0; d < 2; ++d)
    if (emulators_[d])
      ui_[d]->port->setEditText(QString::fromStdString(emulators_[d]->slave_path()));
  // Show the settings in force (they may come from code, not from these fields).
  timeScale_->setValue(s.time_scale);
  faultKind_->setCurrentIndex(0);
  for (int d = 0; d < 2; ++d) {
    const ink::hw::FaultOptions& f = d == 0 ? s.arm : s.pump;
    const long v[] = {f.error_on_line, f.alarm_on_line, f.drop_reply, f.garble_reply,
                      f.disconnect_after};
    for (int k = 0; k < 5; ++k)
      if (v[k] > 0 && faultKind_->currentIndex() == 0) {
        faultKind_->setCurrentIndex(k + 1);
        faultDevice_->setCurrentIndex(d);
        faultN_->setValue(int(v[k]));
      }
  }
  emulatorButton_->setText(tr("Stop emulator"));
  emit message(tr("Emulator running: %1%2")
                   .arg(QString::fromStdString(emulators_[0]->slave_path()),
                        emulators_[1] ? " + " + QString::fromStdString(emulators_[1]->slave_path())
                                      : QString()));
  updateEnabled();
  return true;
}

void HardwareDock::stopEmulator() {
  if (!emulators_[0] && !emulators_[1]) return;
  for (int d = 0; d < 2; ++d) {
    if (!emulators_[d]) continue;
    const QString path = QString::fromStdString(emulators_[d]->slave_path());
    if (isConnected(ink::Device(d)) && ui_[d]->port->currentText() == path)
      session_->closeAll(tr("the emulator stopped"));
  }
  emulators_[0].reset();
  emulators_[1].reset();
  emulatorButton_->setText(tr("Start emulator"));
  updateEnabled();
}

ink::hw::PtyEmulator* HardwareDock::emulator(ink::Device d) const {
  return emulators_[int(d)].get();
}

void HardwareDock::setPortPath(ink::Device d, const QString& path) {
  ui(d).port->setEditText(path);
}

void HardwareDock::connectDevice(ink::Device d) {
  if (isConnected(d) || session_->isOpening(d) || streaming_) return;
  if (d == ink::Device::Pump && rig_ == ink::RigProfile::Grbl) return;
  QString path = ui(d).port->currentText();
  const int sp = path.indexOf(" - ");
  if (sp > 0) path = path.left(sp);
  if (path.isEmpty()) {
    emit message(tr("Connect: no port for the %1").arg(device_name(int(d))));
    return;
  }
  session_->open(d, path, ui(d).baud->currentData().toInt());
  ui(d).state->setText(tr("connecting..."));
  updateEnabled();
}

void HardwareDock::disconnectDevice(ink::Device d) {
  session_->close(d, tr("disconnected by the operator"));
}

void HardwareDock::connectAll() {
  connectDevice(ink::Device::Arm);
  if (rig_ == ink::RigProfile::ArmAndPump) connectDevice(ink::Device::Pump);
}

void HardwareDock::disconnectAll() {
  disconnectDevice(ink::Device::Arm);
  disconnectDevice(ink::Device::Pump);
}

QString HardwareDock::sessionLogPath() const {
  return session_->logPath();
}

QString HardwareDock::stateText(ink::Device d) const {
  return ui(d).state->text();
}

void HardwareDock::onOpened(ink::Device d, bool ok, const QString& msg) {
  const QString name = ui(d).group->title();
  if (ok) {
    // The state is the device's own answer to the handshake's '?'.
    const QString state = session_->status(d).state;
    onStatus(d, session_->status(d));
    emit message(tr("%1 connected: %2%3")
                     .arg(name, msg, state.isEmpty() ? QString() : tr(", state %1").arg(state)));
  } else {
    ui(d).state->setText(tr("not connected"));
    emit message(tr("%1: connect failed: %2").arg(name, msg));
  }
  emit connectedChanged(d, ok, msg);
  updateEnabled();
}

void HardwareDock::setPlanForSend(const ink::DrawingPlan& plan, bool sendable,
                                  const QString& reason) {
  // The same approved plan again (the gate below checks its hash): the progress stays.
  const bool same_program = planSendable_ && sendable && plan.approval.hash == plan_.approval.hash;
  plan_ = plan;
  planSendable_ = sendable;
  planReason_ = reason;
  program_ = {};
  programProblem_.clear();
  if (sendable) {
    // The one send gate (core/program) decides here as well: only an approved, unchanged plan
    // valid for this rig becomes a program.
    ink::ProgramOptions po;
    po.rig = rig_;
    const ink::SendGate gate = ink::sendable(plan, po);
    if (gate.status == ink::SendGate::Status::Invalid)
      programProblem_ = tr("invalid for this rig: %1")
                            .arg(QString::fromStdString(ink::format_issues(gate.issues)));
    else if (!gate.ok())
      programProblem_ = tr("the approval does not match the plan's hash");
    else
      try {
        program_ = ink::make_program(plan, po);
      } catch (const ink::Error& e) {
        programProblem_ = QString::fromStdString(e.what());
      }
  }
  if (!streaming_ && !(sendable && programProblem_.isEmpty())) {
    // The plan this fault happened on is no longer the one to resume.
    resumeFrom_ = -1;
    updateFaultUi();
  }
  if (!streaming_ && !same_program) acked_ = done_ = 0;
  updateProgressText();
  updateEnabled();
}

bool HardwareDock::canSend(QString* why) const {
  QString r = blocker();
  if (r.isEmpty() && resumeFrom_ >= 0)
    r = tr("the stopped stream can be resumed from line %1 (or press Start over)").arg(resumeFrom_);
  if (why) *why = r;
  return r.isEmpty();
}

QString HardwareDock::blocker() const {
  QString r;
  if (streaming_)
    r = tr("streaming");
  else if (!planSendable_)
    r = planReason_.isEmpty() ? tr("no approved plan") : planReason_;
  else if (!programProblem_.isEmpty())
    r = programProblem_;
  else if (!rigConnected())
    r = rig_ == ink::RigProfile::Grbl ? tr("connect the GRBL controller")
                                      : tr("connect the arm and the pump");
  return r;
}

QString HardwareDock::sendSummary() const {
  const auto seconds = ink::estimate_duration(program_);
  QString devices;
  for (int d = 0; d < (rig_ == ink::RigProfile::Grbl ? 1 : 2); ++d)
    devices += QString("\n  %1: %2 (%3)")
                   .arg(ui_[d]->group->title(), ui_[d]->port->currentText(),
                        session_->banner(ink::Device(d)));
  const QString name = QString::fromStdString(plan_.scene.name);
  return tr("Send the approved plan%1 to the rig?\n\nPlan hash %2, approved by %3.\n"
            "%4 program lines, about %5 of motion.\nDevices:%6\n\n"
            "To stop: the E-STOP button or Shift+Esc at any time, Esc while the rig moves; "
            "Pause holds the feed.")
      .arg(name.isEmpty() ? QString() : " \"" + name + "\"")
      .arg(QString::fromStdString(plan_.approval.hash.substr(0, 12)))
      .arg(QString::fromStdString(plan_.approval.by))
      .arg(program_.lines.size())
      .arg(seconds < 120 ? tr("%1 s").arg(seconds, 0, 'f', 0)
                         : tr("%1 min").arg(seconds / 60, 0, 'f', 1))
      .arg(devices);
}

void HardwareDock::send(bool confirmed) {
  if (!canSend()) return;
  if (!confirmed && QMessageBox::question(this, tr("Send the plan"), sendSummary(),
                                          QMessageBox::Yes | QMessageBox::Cancel,
                                          QMessageBox::Cancel) != QMessageBox::Yes)
    return;
  if (!canSend()) return;  // something changed while the question was open
  acked_ = done_ = 0;
  startStream(0);
}

void HardwareDock::startStream(long from) {
  streaming_ = true;
  paused_ = false;
  streamFrom_ = from;
  streamClock_.start();
  resumeFrom_ = -1;
  updateFaultUi();
  updateProgressText();
  updateEnabled();
  emit streamStarted(from, long(program_.lines.size()));
  session_->stream(program_, plan_.approval.hash, from);
}

void HardwareDock::pause() {
  if (!streaming_ || paused_) return;
  session_->hold(true);
  paused_ = true;
  updateProgressText();
  updateEnabled();
  emit message(tr("Feed hold sent"));
}

void HardwareDock::resume() {
  if (!streaming_ || !paused_) return;
  session_->hold(false);
  paused_ = false;
  updateProgressText();
  updateEnabled();
  emit message(tr("Cycle resume sent"));
}

void HardwareDock::abort() {
  if (!streaming_) return;
  session_->cancel();
  emit message(tr("Abort requested"));
}

void HardwareDock::estop() {
  if (!session_->anyOpen() && !streaming_) return;
  session_->estop();
  emit message(tr("E-STOP"));
}

void HardwareDock::resumeFromFault(bool confirmed) {
  if (resumeFrom_ < 0 || streaming_) return;
  const QString why = blocker();
  if (!why.isEmpty()) {
    emit message(tr("Cannot resume: %1").arg(why));
    return;
  }
  if (!confirmed) {
    const QString line = resumeFrom_ < long(program_.lines.size())
                             ? QString::fromStdString(program_.lines[resumeFrom_].text)
                             : QString();
    const auto answer = QMessageBox::question(
        this, tr("Resume the stream"),
        tr("Resume from program line %1 (\"%2\")?\n\nBoth devices were reset: they are unlocked "
           "($X), the modal state and the pump are restored, then the stream continues. Lines "
           "acknowledged but still queued at the reset were not executed; after an alarm the "
           "position may be lost (re-home if the rig needs it). Check the rig first.")
            .arg(resumeFrom_)
            .arg(line),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
    if (answer != QMessageBox::Yes) return;
  }
  startStream(resumeFrom_);
}

void HardwareDock::sendConsole(ink::Device d, const QString& line) {
  if (!isConnected(d) || streaming_) return;
  ui(d).console->appendPlainText("> " + line);
  session_->console(d, line);
}

void HardwareDock::onProgress(long acked, long done, long) {
  if (!streaming_) return;
  acked_ = acked;
  done_ = std::max(done_, done);  // a resume starts again below what was acknowledged
  updateProgressText();
}

int HardwareDock::progressValue() const {
  return progress_->value();
}

QString HardwareDock::progressText() const {
  return progressLabel_->text();
}

void HardwareDock::updateProgressText() {
  const long total = long(program_.lines.size());
  if (total == 0) {
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("no plan to send"));
    progressLabel_->clear();
    return;
  }
  progress_->setRange(0, int(total));
  progress_->setValue(int(std::clamp(done_, 0L, total)));
  progress_->setFormat(tr("%v / %m lines done"));
  if (!streaming_) {
    if (!lastReport_ && done_ == 0) progressLabel_->setText(tr("not sent yet"));
    return;
  }
  QString text;
  if (acked_ <= streamFrom_) {
    text = streamFrom_ > 0 ? tr("resuming at line %1 of %2").arg(streamFrom_).arg(total)
                           : tr("starting: %1 lines").arg(total);
  } else {
    QString step;
    const int s = program_.lines[std::size_t(std::min(acked_, total) - 1)].step;
    if (s >= 0 && s < int(plan_.steps.size())) {
      const auto& ps = plan_.steps[std::size_t(s)];
      step =
          ps.kind == ink::PlanStep::Kind::Stroke
              ? tr(" - step %1 (stroke %2)").arg(s).arg(QString::fromStdString(ps.stroke.circuit))
              : tr(" - step %1 (pick %2)").arg(s).arg(QString::fromStdString(ps.pick_place.object));
    }
    ink::MachineProgram rest;
    rest.lines.assign(program_.lines.begin() + std::clamp(done_, 0L, total), program_.lines.end());
    text = tr("%1 of %2 lines acknowledged, %3 done%4 - %5 s elapsed, about %6 s left")
               .arg(acked_)
               .arg(total)
               .arg(done_)
               .arg(step)
               .arg(streamClock_.elapsed() / 1000.0, 0, 'f', 1)
               .arg(ink::estimate_duration(rest), 0, 'f', 0);
  }
  if (paused_) text += tr(" - PAUSED (feed hold): Resume continues");
  progressLabel_->setText(text);
}

void HardwareDock::onFinished(const ink::hw::StreamReport& r) {
  streaming_ = false;
  paused_ = false;
  lastReport_ = r;
  using S = ink::hw::StreamStatus;
  if (r.status == S::Done) {
    resumeFrom_ = -1;
    done_ = long(program_.lines.size());
    updateProgressText();
    progressLabel_->setText(tr("done: %1 lines in %2 s, every line acknowledged")
                                .arg(r.last_acked + 1)
                                .arg(r.seconds, 0, 'f', 1));
  } else if (r.status == S::Refused) {
    resumeFrom_ = -1;
    updateProgressText();
    progressLabel_->setText(tr("refused: %1").arg(QString::fromStdString(r.message)));
  } else {
    resumeFrom_ = r.resume_from();
    updateProgressText();
    progressLabel_->setText(tr("stopped (%1): %2 of %3 lines done")
                                .arg(ink::hw::to_string(r.status))
                                .arg(done_)
                                .arg(program_.lines.size()));
  }
  updateFaultUi();
  updateEnabled();
  emit message(
      tr("Stream %1: %2").arg(ink::hw::to_string(r.status), QString::fromStdString(r.message)));
  emit streamFinished(r);
}

void HardwareDock::updateFaultUi() {
  if (!lastReport_ || resumeFrom_ < 0) {
    faultLabel_->hide();
    resumeFaultButton_->hide();
    startOverButton_->hide();
    return;
  }
  const ink::hw::StreamReport& r = *lastReport_;
  const QString what =
      r.status == ink::hw::StreamStatus::Fault
          ? tr("FAULT (%1) on the %2: %3")
                .arg(ink::hw::to_string(r.fault), QString::fromStdString(r.device),
                     QString::fromStdString(r.message.rfind(r.device + ": ", 0) == 0
                                                ? r.message.substr(r.device.size() + 2)
                                                : r.message))
          : tr("Stopped (%1): %2")
                .arg(ink::hw::to_string(r.status), QString::fromStdString(r.message));
  const QString last =
      r.last_acked >= 0 && r.last_acked < long(program_.lines.size())
          ? tr("Last acknowledged line: %1 \"%2\".")
                .arg(r.last_acked)
                .arg(QString::fromStdString(program_.lines[std::size_t(r.last_acked)].text))
          : tr("No line was acknowledged.");
  const QString done =
      r.last_done < 0 ? tr(" No line is known to have been executed (an ok only means queued).")
      : r.resume_from() <= r.last_done
          ? tr(" Executed up to line %1 (an ok only means queued); the ink was on there, so the "
               "resume traces that stroke again from its start.")
                .arg(r.last_done)
          : tr(" Executed up to line %1 (an ok only means queued).").arg(r.last_done);
  faultLabel_->setText(what + "\n" + tr("Pump forced off, both devices reset. ") + last + done);
  faultLabel_->show();
  resumeFaultButton_->setText(tr("Resume from line %1...").arg(resumeFrom_));
  resumeFaultButton_->show();
  startOverButton_->show();
}

void HardwareDock::updateEnabled() {
  const bool any = session_->anyOpen();
  bool opening = false;
  for (int d = 0; d < 2; ++d) {
    DeviceUi& u = *ui_[d];
    const bool open = isConnected(ink::Device(d));
    const bool busy = session_->isOpening(ink::Device(d));
    opening = opening || busy;
    u.connect->setText(open ? tr("Disconnect") : tr("Connect"));
    u.connect->setEnabled(!busy && !streaming_);
    u.port->setEnabled(!open && !busy);
    u.baud->setEnabled(!open && !busy);
    u.input->setEnabled(open && !streaming_);
  }
  rigCombo_->setEnabled(!any && !streaming_ && !opening);
  connectAll_->setText(any ? tr("Disconnect all") : tr("Connect all"));
  connectAll_->setEnabled(!streaming_);
  emulatorButton_->setEnabled(!streaming_);
  estopButton_->setEnabled(any || streaming_);
  estopAction_->setEnabled(any || streaming_);
  // Esc stops only what moves; otherwise it is the focused widget's Esc.
  escAction_->setEnabled(streaming_ || session_->inMotion());
  QString why;
  const bool ok = canSend(&why);
  sendButton_->setEnabled(ok);
  sendAction_->setEnabled(ok);
  sendReason_->setText(ok || streaming_ ? QString() : tr("Send disabled: %1").arg(why));
  sendReason_->setVisible(!ok && !streaming_);
  pauseButton_->setEnabled(streaming_ && !paused_);
  resumeButton_->setEnabled(streaming_ && paused_);
  abortButton_->setEnabled(streaming_);
  resumeFaultButton_->setEnabled(!streaming_ && resumeFrom_ >= 0 && blocker().isEmpty());
  startOverButton_->setEnabled(!streaming_ && resumeFrom_ >= 0);
}

void HardwareDock::onStatus(ink::Device d, const ink::hw::DeviceStatus& status) {
  DeviceUi& u = ui(d);
  u.state->setText(status.state.isEmpty() ? tr("connected") : status.state);
  const bool alarm = status.state.startsWith("Alarm") || status.state == "no answer";
  const bool hold = status.state.startsWith("Hold");
  u.state->setStyleSheet(alarm  ? "color:#c62828;font-weight:bold;"
                         : hold ? "color:#b26a00;font-weight:bold;"
                                : "");
  if (status.has_position) u.pos->setText(position_text(status));
  escAction_->setEnabled(streaming_ || session_->inMotion());
}

QString HardwareDock::logViewText() const {
  return logView_->toPlainText();
}

void HardwareDock::tailSessionLog() {
  const QString path = session_->logPath();
  if (path.isEmpty()) return;
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return;
  if (f.size() < logOffset_) logOffset_ = 0;
  if (f.size() == logOffset_) return;
  f.seek(logOffset_);
  QByteArray data = f.read(std::min<qint64>(f.size() - logOffset_, 1 << 20));
  const int nl = data.lastIndexOf('\n');
  if (nl < 0) return;
  data.truncate(nl);
  logOffset_ += nl + 1;
  logView_->appendPlainText(QString::fromUtf8(data));
  // Follow the end unless the operator scrolled up (logFollow_ changes only on their
  // scrolling, not when the layout around the view changes, e.g. a fault banner appears).
  if (logFollow_)
    QTimer::singleShot(0, logView_, [v = logView_] {
      v->verticalScrollBar()->setValue(v->verticalScrollBar()->maximum());
      v->horizontalScrollBar()->setValue(0);
    });
}

bool HardwareDock::eventFilter(QObject* obj, QEvent* ev) {
  // A modal dialog (the resume confirmation, the approval's name) blocks the shortcuts and the
  // button: Shift+Esc, and Esc while the rig moves, still reach the devices (and the dialog
  // closes as usual).
  if (ev->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(ev)->key() == Qt::Key_Escape &&
      QApplication::activeModalWidget() && obj->isWidgetType() &&
      static_cast<QWidget*>(obj)->window() == QApplication::activeModalWidget()) {
    const auto* k = static_cast<QKeyEvent*>(ev);
    const bool shift = k->modifiers() & Qt::ShiftModifier;
    if ((shift && estopAction_->isEnabled()) || (!shift && escAction_->isEnabled())) {
      // The same key event passes here once per widget it propagates to: act once.
      if (k != lastEsc_ || k->timestamp() != lastEscTime_) estop();
      lastEsc_ = k;
      lastEscTime_ = k->timestamp();
    }
    return false;
  }
  if (ev->type() == QEvent::KeyPress)
    for (int d = 0; d < 2; ++d) {
      DeviceUi& u = *ui_[d];
      if (obj != u.input) continue;
      const int key = static_cast<QKeyEvent*>(ev)->key();
      if (key != Qt::Key_Up && key != Qt::Key_Down) break;
      if (u.history.isEmpty()) return true;
      u.history_at =
          std::clamp(u.history_at + (key == Qt::Key_Up ? -1 : 1), 0, int(u.history.size()));
      u.input->setText(u.history_at < u.history.size() ? u.history[u.history_at] : QString());
      return true;
    }
  return QDockWidget::eventFilter(obj, ev);
}

}  // namespace ink::widgets
