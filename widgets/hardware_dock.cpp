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
#include <QSerialPort>
#include <QSerialPortInfo>
#include <QSpinBox>
#include <QTabWidget>
#include <QTextCursor>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <atomic>
#include <functional>
#include <mutex>

#include "core/program/gcode_writer.h"
#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/util/error.h"
#include "core/util/resources.h"
#include "hw/grbl_channel.h"
#include "hw/grbl_reply.h"
#include "hw/pty_emulator.h"
#include "hw/session_log.h"

Q_DECLARE_METATYPE(ink::hw::StreamReport)
Q_DECLARE_METATYPE(ink::MachineProgram)
Q_DECLARE_METATYPE(ink::hw::StreamerOptions)

namespace ink::widgets {

namespace {

const char* device_name(int d) {
  return d == 0 ? "arm" : "pump";
}

/// A QIODevice in front of a serial port: the streamer and the channels use it like the port,
/// while it (1) sees every received line (live state, position and acknowledgement count during
/// a stream) and (2) lets another thread queue real-time bytes (feed hold / resume), which go
/// out at the next read or write, that is within the streamer's 5 ms poll. A hang-up of the
/// port closes it, which the channel reports as a disconnect.
class TapDevice : public QIODevice {
 public:
  TapDevice(QSerialPort* port, std::string name, std::function<void(const std::string&)> on_line)
      : port_(port), name_(std::move(name)), on_line_(std::move(on_line)) {
    QIODevice::open(QIODevice::ReadWrite | QIODevice::Unbuffered);
  }
  bool isSequential() const override { return true; }
  qint64 bytesAvailable() const override {
    return port_->bytesAvailable() + QIODevice::bytesAvailable();
  }
  bool waitForReadyRead(int ms) override {
    flushPending();
    if (port_->bytesAvailable() > 0) return true;
    const bool r = port_->waitForReadyRead(ms);
    check();
    return r;
  }
  /// Queues a real-time byte (any thread); logged when it is written.
  void inject(char c) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ += c;
  }
  /// Writes queued real-time bytes (owning thread).
  void flushPending() {
    std::string out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out.swap(pending_);
    }
    if (out.empty() || !port_->isOpen()) return;
    port_->write(out.data(), static_cast<qint64>(out.size()));
    port_->flush();
    if (log) log->sent(name_, out);
  }
  hw::SessionLog* log = nullptr;  ///< where injected bytes are logged

 protected:
  qint64 readData(char* data, qint64 max) override {
    flushPending();
    const qint64 n = port_->read(data, max);
    check();
    if (n <= 0) return n < 0 ? 0 : n;
    partial_.append(data, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (;;) {
      const auto nl = partial_.find('\n', start);
      if (nl == std::string::npos) break;
      on_line_(partial_.substr(start, nl + 1 - start));
      start = nl + 1;
    }
    partial_.erase(0, start);
    if (partial_.size() > 512) partial_.clear();
    return n;
  }
  qint64 writeData(const char* data, qint64 len) override {
    flushPending();
    if (!port_->isOpen()) return -1;
    const qint64 n = port_->write(data, len);
    port_->flush();
    return n;
  }

 private:
  void check() {
    if ((port_->error() == QSerialPort::ResourceError || !port_->isOpen()) && isOpen())
      QIODevice::close();
  }
  QSerialPort* port_;
  std::string name_;
  std::function<void(const std::string&)> on_line_;
  std::mutex mutex_;
  std::string pending_;
  std::string partial_;
};

/// "x, y, z" of a status report's MPos field, or empty.
QString mpos_of(const std::string& status) {
  const auto p = status.find("MPos:");
  if (p == std::string::npos) return {};
  const auto e = status.find_first_of("|>", p);
  QString v = QString::fromStdString(status.substr(p + 5, e == std::string::npos ? e : e - p - 5));
  return v.replace(',', ", ") + " mm";
}

}  // namespace

/// The device thread: owns the serial ports, the session log and the streamer. Slots run in
/// the device thread (queued from the dock); requestEstop/requestRealtime/requestCancel are
/// thread-safe and act within milliseconds even while a stream runs.
class DeviceLink : public QObject {
  Q_OBJECT

 public:
  DeviceLink() {
    poll_ = new QTimer(this);
    poll_->setInterval(250);
    connect(poll_, &QTimer::timeout, this, &DeviceLink::idlePoll);
  }
  ~DeviceLink() override { closeAll(); }

  /// E-STOP from any thread: the running stream's E-STOP request, and a queued one for idle.
  void requestEstop() {
    pending_estop_.store(true);
    {
      std::lock_guard<std::mutex> lock(streamer_mutex_);
      if (streaming_.load() && streamer_) streamer_->request_estop();
    }
    QMetaObject::invokeMethod(this, &DeviceLink::estopNow, Qt::QueuedConnection);
  }
  /// A real-time byte to every open device (feed hold '!', resume '~'). The running stream
  /// is told of the operator's hold first, so the Hold it causes is not taken for a fault.
  void requestRealtime(char c) {
    if (c == '!' || c == '~') {
      std::lock_guard<std::mutex> lock(streamer_mutex_);
      if (streamer_) streamer_->set_operator_hold(c == '!');
    }
    {
      std::lock_guard<std::mutex> lock(taps_mutex_);
      for (auto& p : ports_)
        if (p.tap) p.tap->inject(c);
    }
    QMetaObject::invokeMethod(this, &DeviceLink::flushAll, Qt::QueuedConnection);
  }
  /// Asks the running stream to stop (pump off, resets).
  void requestCancel() { cancel_.cancel(); }

 public slots:
  void open(int dev, const QString& path, int baud, const QString& banner, int rig,
            const QString& log_path, const ink::hw::StreamerOptions& options) {
    close(dev, QString());
    rig_ = rig;
    options_ = options;
    auto sp = std::make_unique<QSerialPort>();
    sp->setPortName(path);
    sp->setBaudRate(baud);
    sp->setDataBits(QSerialPort::Data8);
    sp->setParity(QSerialPort::NoParity);
    sp->setStopBits(QSerialPort::OneStop);
    sp->setFlowControl(QSerialPort::NoFlowControl);
    if (!sp->open(QIODevice::ReadWrite)) {
      emit opened(dev, false, path + ": " + sp->errorString(), QString());
      return;
    }
    if (!log_) {
      try {
        log_ = std::make_unique<hw::SessionLog>(log_path.toStdString());
      } catch (const ink::Error& e) {
        emit opened(dev, false, QString::fromStdString(e.what()), QString());
        return;
      }
    }
    sp->clear(QSerialPort::Input);  // an earlier session's last replies are stale
    auto tap = std::make_unique<TapDevice>(sp.get(), device_name(dev),
                                           [this, dev](const std::string& l) { onLine(dev, l); });
    tap->log = log_.get();
    hw::ChannelOptions co = dev == 0 ? options_.arm : options_.pump;
    co.banner_prefix = banner.toStdString();
    blocking_ = true;
    std::string err;
    const bool ok = hw::GrblChannel(tap.get(), co, log_.get()).handshake(&err);
    blocking_ = false;
    if (!ok) {
      emit opened(dev, false, QString::fromStdString(err), QString());
      return;
    }
    connect(sp.get(), &QSerialPort::readyRead, this, [this, dev] { readIdle(dev); });
    connect(
        sp.get(), &QSerialPort::errorOccurred, this, [this, dev](QSerialPort::SerialPortError e) {
          // A hang-up while idle (during a stream the streamer reports it as a fault).
          if (e == QSerialPort::ResourceError && !blocking_)
            QMetaObject::invokeMethod(
                this, [this, dev] { close(dev, "disconnected (hang-up)"); }, Qt::QueuedConnection);
        });
    {
      std::lock_guard<std::mutex> lock(streamer_mutex_);
      streamer_.reset();  // the devices changed: a fresh streamer at the next stream
    }
    {
      std::lock_guard<std::mutex> lock(taps_mutex_);
      ports_[dev].sp = std::move(sp);
      ports_[dev].tap = std::move(tap);
      ports_[dev].console_pending = 0;
    }
    suspend_idle_ = false;
    if (!poll_->isActive()) poll_->start();
    emit opened(dev, true, QString::fromStdString(err), QString::fromStdString(log_->path()));
  }

  void close(int dev, const QString& why) {
    if (!ports_[dev].sp) return;
    {
      std::lock_guard<std::mutex> lock(streamer_mutex_);
      streamer_.reset();
    }
    {
      std::lock_guard<std::mutex> lock(taps_mutex_);
      ports_[dev].tap.reset();
      ports_[dev].sp.reset();
    }
    if (log_) log_->note(device_name(dev), "closed " + why.toStdString());
    if (!ports_[0].sp && !ports_[1].sp) {
      poll_->stop();
      log_.reset();  // the session ends with the last device
    }
    emit closed(dev, why);
  }

  void closeAll() {
    close(0, QStringLiteral("disconnect"));
    close(1, QStringLiteral("disconnect"));
  }

  void console(int dev, const QString& line) {
    Port& p = ports_[dev];
    if (!p.tap || streaming_.load()) return;
    suspend_idle_ = false;
    const std::string text = line.toStdString();
    if (text.size() == 1 &&
        (text[0] == '?' || text[0] == '!' || text[0] == '~' || text[0] == 0x18)) {
      p.tap->write(text.data(), 1);  // real-time byte, no reply counted
      show_status_once_[dev] = text[0] == '?';
    } else {
      p.tap->write((text + "\n").data(), static_cast<qint64>(text.size() + 1));
      ++p.console_pending;
    }
    if (log_) log_->sent(device_name(dev), text.size() == 1 ? text : text + "\n");
  }

  void stream(const ink::MachineProgram& program, const QString& hash, long from) {
    hw::StreamReport rep;
    rep.last_acked = from - 1;
    const bool pump = rig_ == int(ink::RigProfile::ArmAndPump);
    if (!ports_[0].tap || (pump && !ports_[1].tap)) {
      rep.status = hw::StreamStatus::Refused;
      rep.message = "the rig's devices are not connected";
      emit finished(rep);
      return;
    }
    ensureStreamer();
    // Let console replies arrive first: an "ok" nobody in the streamer asked for is a fault.
    QElapsedTimer t;
    t.start();
    while ((ports_[0].console_pending > 0 || ports_[1].console_pending > 0) && t.elapsed() < 1500)
      for (int d = 0; d < 2; ++d)
        if (ports_[d].sp && ports_[d].sp->waitForReadyRead(10)) readIdle(d);
    cancel_.reset();
    const long n = static_cast<long>(program.lines.size());
    long restore = 0;
    if (from > 0 || needs_restore_) {
      restore = (pump ? 2 : 1) + 1 + (program.feed_before(static_cast<std::size_t>(from)) > 0) +
                (pump ? 1 : 0) + (program.pump_rate_before(static_cast<std::size_t>(from)) > 0);
    }
    oks_ = 0;
    base_ = from - restore;
    total_ = n;
    program_ = &program;
    blocking_ = true;
    streaming_.store(true);
    if (pending_estop_.exchange(false)) {
      streamer_->estop();
      rep.status = hw::StreamStatus::EStopped;
      rep.message = "E-STOP";
    } else {
      rep = streamer_->run(program, hash.toStdString(), from, &cancel_);
    }
    streaming_.store(false);
    blocking_ = false;
    program_ = nullptr;
    if (rep.status == hw::StreamStatus::EStopped) pending_estop_.store(false);
    if (rep.status == hw::StreamStatus::Done) needs_restore_ = false;
    if (rep.status != hw::StreamStatus::Done && rep.status != hw::StreamStatus::Refused) {
      needs_restore_ = true;
      suspend_idle_ = true;  // the reset banners belong to the streamer's next resume
    }
    emit progress(rep.last_acked + 1, total_);
    // A device that hung up is gone: the operator reconnects it (then may resume).
    if (rep.fault == hw::FaultKind::Disconnect)
      for (int d = 0; d < 2; ++d)
        if (rep.device == device_name(d) && ports_[d].sp)
          QMetaObject::invokeMethod(
              this, [this, d] { close(d, "disconnected (hang-up)"); }, Qt::QueuedConnection);
    emit finished(rep);
  }

  void estopNow() {
    if (!pending_estop_.exchange(false)) return;
    if (streaming_.load()) return;  // the stream handles it
    blocking_ = true;
    if (ensureStreamer()) {
      streamer_->estop();
      needs_restore_ = true;
    } else {  // a rig not fully connected: the same bytes to whatever is open
      if (ports_[0].tap) {
        ports_[0].tap->write("!", 1);
        ports_[0].tap->write("\x18", 1);
      }
      if (ports_[1].tap) {
        ports_[1].tap->write("M5\n", 3);
        ports_[1].tap->write("\x18", 1);
      }
      if (log_) log_->note("host", "E-STOP (devices of an incomplete rig)");
    }
    blocking_ = false;
    suspend_idle_ = true;
    emit estopped();
  }

  void flushAll() {
    for (auto& p : ports_)
      if (p.tap) p.tap->flushPending();
  }

 signals:
  void opened(int dev, bool ok, const QString& message, const QString& log_path);
  void closed(int dev, const QString& why);
  void status(int dev, const QString& state, const QString& pos);
  void consoleText(int dev, const QString& text);
  void progress(long acked, long total);
  void finished(const ink::hw::StreamReport& report);
  void estopped();

 private:
  struct Port {
    std::unique_ptr<QSerialPort> sp;
    std::unique_ptr<TapDevice> tap;
    int console_pending = 0;  ///< console lines still waiting for ok/error
  };

  bool ensureStreamer() {
    const bool pump = rig_ == int(ink::RigProfile::ArmAndPump);
    if (!ports_[0].tap || (pump && !ports_[1].tap)) return false;
    std::lock_guard<std::mutex> lock(streamer_mutex_);
    if (!streamer_) {
      hw::StreamerOptions o = options_;
      streamer_ = std::make_unique<hw::ProgramStreamer>(
          ports_[0].tap.get(), pump ? ports_[1].tap.get() : nullptr, o, log_.get());
    }
    return true;
  }

  void idlePoll() {
    if (streaming_.load() || suspend_idle_ || blocking_) return;
    for (auto& p : ports_)
      if (p.tap) p.tap->write("?", 1);
  }

  void readIdle(int dev) {
    if (blocking_ || !ports_[dev].tap) return;  // a channel is reading: its bytes
    ports_[dev].tap->readAll();                 // lines go through onLine()
    if (!ports_[dev].tap->isOpen()) close(dev, QStringLiteral("disconnected (hang-up)"));
  }

  /// Every received line (idle, handshake or stream).
  void onLine(int dev, const std::string& raw) {
    const hw::GrblReply r = hw::GrblReply::parse(raw);
    if (r.kind == hw::GrblReply::Kind::Status) {
      emit status(dev, QString::fromStdString(r.state), mpos_of(r.text));
      if (!show_status_once_[dev]) return;
      show_status_once_[dev] = false;
    }
    if (r.kind == hw::GrblReply::Kind::Empty) return;
    if (streaming_.load()) {
      if (r.kind == hw::GrblReply::Kind::Ok) {
        ++oks_;
        if (!last_emit_.isValid() || last_emit_.elapsed() >= 50) {
          last_emit_.start();
          emit progress(std::clamp(base_ + oks_, 0L, total_), total_);
        }
      } else if (r.kind != hw::GrblReply::Kind::Status) {
        emit consoleText(dev, QString::fromStdString(r.text));
      }
      return;
    }
    if (!blocking_) {  // idle: console replies (the channels log their own traffic)
      if (log_) log_->received(device_name(dev), raw);
      if ((r.kind == hw::GrblReply::Kind::Ok || r.kind == hw::GrblReply::Kind::Error) &&
          ports_[dev].console_pending > 0)
        --ports_[dev].console_pending;
    }
    emit consoleText(dev, QString::fromStdString(r.text));
  }

  Port ports_[2];
  std::unique_ptr<hw::SessionLog> log_;
  std::mutex streamer_mutex_;  ///< guards streamer_ against requestEstop() from the GUI
  std::mutex taps_mutex_;      ///< guards the taps against requestRealtime()
  std::unique_ptr<hw::ProgramStreamer> streamer_;
  int rig_ = int(ink::RigProfile::ArmAndPump);
  hw::StreamerOptions options_;
  QTimer* poll_ = nullptr;
  bool blocking_ = false;       ///< a channel owns the bytes now (handshake, stream, E-STOP)
  bool suspend_idle_ = false;   ///< after a reset: leave the banners to the next resume
  bool needs_restore_ = false;  ///< mirrors the streamer's: the next run restores first
  bool show_status_once_[2] = {false, false};
  std::atomic<bool> streaming_{false};
  std::atomic<bool> pending_estop_{false};
  ink::CancelToken cancel_;
  long oks_ = 0, base_ = 0, total_ = 0;
  const ink::MachineProgram* program_ = nullptr;
  QElapsedTimer last_emit_;
};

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
  qRegisterMetaType<ink::hw::StreamReport>();
  qRegisterMetaType<ink::MachineProgram>();
  qRegisterMetaType<ink::hw::StreamerOptions>();
  log_dir_ = QString::fromStdString(ink::session_log_dir());
  streamer_options_.arm.banner_prefix.clear();
  ui_[0] = std::make_unique<DeviceUi>();
  ui_[1] = std::make_unique<DeviceUi>();
  buildUi();

  thread_ = new QThread(this);
  thread_->setObjectName("ink-devices");
  link_ = new DeviceLink;
  link_->moveToThread(thread_);
  connect(thread_, &QThread::finished, link_, &QObject::deleteLater);
  thread_->start();

  connect(link_, &DeviceLink::opened, this,
          [this](int dev, bool ok, const QString& msg, const QString& log_path) {
            connecting_[dev] = false;
            connected_[dev] = ok;
            if (ok && log_path != log_path_) {
              log_path_ = log_path;
              log_offset_ = 0;
              log_view_->clear();
              log_path_label_->setText(tr("Session log: %1").arg(log_path));
            }
            const QString name = dev == 0 ? ui_[0]->group->title() : tr("Pump");
            const QString text = ok ? tr("%1 connected (%2)").arg(name, msg)
                                    : tr("%1: connect failed: %2").arg(name, msg);
            ui_[dev]->state->setText(ok ? tr("connected") : tr("not connected"));
            emit message(text);
            emit connectedChanged(ink::Device(dev), ok, msg);
            updateEnabled();
          });
  connect(link_, &DeviceLink::closed, this, [this](int dev, const QString& why) {
    const bool was = connected_[dev];
    connected_[dev] = false;
    connecting_[dev] = false;
    ui_[dev]->state->setText(tr("not connected"));
    ui_[dev]->pos->clear();
    if (was) emit connectedChanged(ink::Device(dev), false, why);
    updateEnabled();
  });
  connect(link_, &DeviceLink::status, this, &HardwareDock::onStatus);
  connect(link_, &DeviceLink::consoleText, this, &HardwareDock::onConsole);
  connect(link_, &DeviceLink::progress, this, &HardwareDock::onProgress);
  connect(link_, &DeviceLink::finished, this, &HardwareDock::onFinished);
  connect(link_, &DeviceLink::estopped, this,
          [this] { emit message(tr("E-STOP sent to the connected devices")); });
  log_timer_ = new QTimer(this);
  log_timer_->setInterval(200);
  connect(log_timer_, &QTimer::timeout, this, &HardwareDock::tailSessionLog);
  log_timer_->start();
  // Lines that arrived while the dock was hidden (e.g. tabbed behind another dock) are laid
  // out lazily: show the end when it comes back.
  connect(this, &QDockWidget::visibilityChanged, this, [this](bool visible) {
    if (!visible) return;
    QTimer::singleShot(0, log_view_, [v = log_view_] {
      v->moveCursor(QTextCursor::End);
      v->horizontalScrollBar()->setValue(0);
    });
  });
  refreshPorts();
  updateEnabled();
}

HardwareDock::~HardwareDock() {
  if (streaming_) link_->requestEstop();
  QMetaObject::invokeMethod(link_, &DeviceLink::closeAll, Qt::BlockingQueuedConnection);
  thread_->quit();
  thread_->wait();
  for (auto& e : emulators_) e.reset();
}

void HardwareDock::buildUi() {
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  auto* body = new QWidget(scroll);
  auto* v = new QVBoxLayout(body);

  estop_button_ = new QPushButton(tr("E-STOP  (Esc)"), body);
  estop_button_->setMinimumHeight(56);
  estop_button_->setStyleSheet(
      "QPushButton{background:#c62828;color:white;font-size:20px;font-weight:bold;"
      "border:3px solid #7f0000;border-radius:6px;} QPushButton:pressed{background:#7f0000;}");
  estop_button_->setToolTip(tr("Feed hold + reset to the arm, pump off + reset to the pump"));
  v->addWidget(estop_button_);
  estop_action_ = new QAction(tr("E-STOP"), this);
  estop_action_->setShortcut(QKeySequence(Qt::Key_Escape));
  estop_action_->setShortcutContext(Qt::ApplicationShortcut);
  addAction(estop_action_);
  qApp->installEventFilter(this);  // Esc inside modal dialogs too (see eventFilter)
  connect(estop_action_, &QAction::triggered, this, &HardwareDock::estop);
  connect(estop_button_, &QPushButton::clicked, this, &HardwareDock::estop);

  auto* rig_row = new QHBoxLayout;
  rig_combo_ = new QComboBox(body);
  rig_combo_->addItem(tr("arm + pump (two ports)"), int(ink::RigProfile::ArmAndPump));
  rig_combo_->addItem(tr("single GRBL (pump on spindle)"), int(ink::RigProfile::Grbl));
  connect(rig_combo_, &QComboBox::currentIndexChanged, this,
          [this](int) { setRig(static_cast<ink::RigProfile>(rig_combo_->currentData().toInt())); });
  connect_all_ = new QPushButton(tr("Connect all"), body);
  connect(connect_all_, &QPushButton::clicked, this, [this] {
    if (connected_[0] || connected_[1])
      disconnectAll();
    else
      connectAll();
  });
  connect_action_ = new QAction(tr("Connect devices"), this);
  connect(connect_action_, &QAction::triggered, this, &HardwareDock::connectAll);
  rig_row->addWidget(new QLabel(tr("Rig:"), body));
  rig_row->addWidget(rig_combo_, 1);
  rig_row->addWidget(connect_all_);
  v->addLayout(rig_row);

  auto* emu = new QGroupBox(tr("Emulator (dry run on pseudo-terminals)"), body);
  auto* ef = new QVBoxLayout(emu);
  time_scale_ = new QDoubleSpinBox(emu);
  time_scale_->setRange(0, 10);
  time_scale_->setDecimals(2);
  time_scale_->setSingleStep(0.1);
  time_scale_->setValue(1.0);
  time_scale_->setToolTip(tr("Real seconds per emulated second of motion (0 = instant)"));
  fault_device_ = new QComboBox(emu);
  fault_device_->addItems({tr("arm"), tr("pump")});
  fault_kind_ = new QComboBox(emu);
  fault_kind_->addItems({tr("no fault"), tr("error on line"), tr("alarm on line"), tr("drop reply"),
                         tr("garble reply"), tr("disconnect after")});
  fault_n_ = new QSpinBox(emu);
  fault_n_->setRange(1, 1000000);
  fault_n_->setValue(20);
  fault_n_->setToolTip(tr("Line (or reply) number the fault hits, counted from 1 on that device"));
  emulator_button_ = new QPushButton(tr("Start emulator"), emu);
  emulator_action_ = new QAction(tr("Start emulator"), this);
  connect(emulator_action_, &QAction::triggered, emulator_button_, &QPushButton::click);
  connect(emulator_button_, &QPushButton::clicked, this, [this] {
    if (emulators_[0]) {
      stopEmulator();
      return;
    }
    EmulatorSettings s;
    s.time_scale = time_scale_->value();
    ink::hw::FaultOptions& f = fault_device_->currentIndex() == 0 ? s.arm : s.pump;
    const long n = fault_n_->value();
    switch (fault_kind_->currentIndex()) {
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
  r1->addWidget(time_scale_);
  r1->addStretch();
  r1->addWidget(emulator_button_);
  auto* r2 = new QHBoxLayout;
  r2->addWidget(new QLabel(tr("Inject:"), emu));
  r2->addWidget(fault_kind_, 1);
  r2->addWidget(new QLabel(tr("on"), emu));
  r2->addWidget(fault_device_);
  r2->addWidget(new QLabel(tr("N ="), emu));
  r2->addWidget(fault_n_);
  ef->addLayout(r1);
  ef->addLayout(r2);
  v->addWidget(emu);

  v->addWidget(buildDevice(ink::Device::Arm));
  v->addWidget(buildDevice(ink::Device::Pump));

  auto* sg = new QGroupBox(tr("Stream the approved plan"), body);
  auto* sv = new QVBoxLayout(sg);
  auto* br = new QHBoxLayout;
  send_button_ = new QPushButton(tr("Send"), sg);
  send_button_->setStyleSheet("QPushButton:enabled{font-weight:bold;}");
  pause_button_ = new QPushButton(tr("Pause"), sg);
  pause_button_->setToolTip(tr("Feed hold (!) to the arm and the pump"));
  resume_button_ = new QPushButton(tr("Resume"), sg);
  resume_button_->setToolTip(tr("Cycle resume (~)"));
  abort_button_ = new QPushButton(tr("Abort"), sg);
  abort_button_->setToolTip(tr("Stop the stream: pump off, both devices reset"));
  send_action_ = new QAction(tr("Send plan"), this);
  connect(send_action_, &QAction::triggered, this, &HardwareDock::send);
  connect(send_button_, &QPushButton::clicked, this, &HardwareDock::send);
  connect(pause_button_, &QPushButton::clicked, this, &HardwareDock::pause);
  connect(resume_button_, &QPushButton::clicked, this, &HardwareDock::resume);
  connect(abort_button_, &QPushButton::clicked, this, &HardwareDock::abort);
  for (QPushButton* b : {send_button_, pause_button_, resume_button_, abort_button_})
    br->addWidget(b);
  sv->addLayout(br);
  send_reason_ = new QLabel(sg);
  send_reason_->setWordWrap(true);
  send_reason_->setStyleSheet("color:#664d03;");
  sv->addWidget(send_reason_);
  progress_ = new QProgressBar(sg);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setFormat("%v / %m lines");
  sv->addWidget(progress_);
  progress_label_ = new QLabel(sg);
  sv->addWidget(progress_label_);
  fault_label_ = new QLabel(sg);
  fault_label_->setWordWrap(true);
  fault_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  fault_label_->setStyleSheet("background:#f8d7da;color:#842029;padding:4px;");
  fault_label_->hide();
  sv->addWidget(fault_label_);
  resume_fault_button_ = new QPushButton(sg);
  resume_fault_button_->hide();
  connect(resume_fault_button_, &QPushButton::clicked, this, [this] { resumeFromFault(false); });
  start_over_button_ = new QPushButton(tr("Start over"), sg);
  start_over_button_->setToolTip(
      tr("Forget the stopped stream: Send then starts from line 0 (check the rig first)"));
  start_over_button_->hide();
  connect(start_over_button_, &QPushButton::clicked, this, [this] {
    resume_from_ = -1;
    updateFaultUi();
    updateEnabled();
  });
  auto* fr = new QHBoxLayout;
  fr->addWidget(resume_fault_button_, 1);
  fr->addWidget(start_over_button_);
  sv->addLayout(fr);
  v->addWidget(sg);

  auto* tabs = new QTabWidget(body);
  auto* logw = new QWidget(tabs);
  auto* lv = new QVBoxLayout(logw);
  lv->setContentsMargins(0, 0, 0, 0);
  log_path_label_ = new QLabel(tr("Session log: (starts with the first connection)"), logw);
  log_path_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  log_path_label_->setWordWrap(true);
  log_view_ = new QPlainTextEdit(logw);
  log_view_->setReadOnly(true);
  log_view_->setMaximumBlockCount(5000);
  log_view_->setLineWrapMode(QPlainTextEdit::NoWrap);
  log_view_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  lv->addWidget(log_path_label_);
  lv->addWidget(log_view_);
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
  setWidget(scroll);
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
    if (connected_[int(d)])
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
  log_dir_ = dir;
}

void HardwareDock::setStreamerOptions(const ink::hw::StreamerOptions& options) {
  streamer_options_ = options;
}

void HardwareDock::setRig(ink::RigProfile rig) {
  if (connected_[0] || connected_[1] || streaming_) {
    rig_combo_->setCurrentIndex(rig_combo_->findData(int(rig_)));
    return;
  }
  const bool changed = rig != rig_;
  rig_ = rig;
  rig_combo_->setCurrentIndex(rig_combo_->findData(int(rig)));
  ui_[0]->group->setTitle(rig == ink::RigProfile::Grbl ? tr("GRBL controller") : tr("Arm"));
  ui_[1]->group->setVisible(rig == ink::RigProfile::ArmAndPump);
  if (changed) {
    setPlanForSend(plan_, plan_sendable_, plan_reason_);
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
  time_scale_->setValue(s.time_scale);
  fault_kind_->setCurrentIndex(0);
  for (int d = 0; d < 2; ++d) {
    const ink::hw::FaultOptions& f = d == 0 ? s.arm : s.pump;
    const long v[] = {f.error_on_line, f.alarm_on_line, f.drop_reply, f.garble_reply,
                      f.disconnect_after};
    for (int k = 0; k < 5; ++k)
      if (v[k] > 0 && fault_kind_->currentIndex() == 0) {
        fault_kind_->setCurrentIndex(k + 1);
        fault_device_->setCurrentIndex(d);
        fault_n_->setValue(int(v[k]));
      }
  }
  emulator_button_->setText(tr("Stop emulator"));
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
    if (connected_[d] && ui_[d]->port->currentText() == path) disconnectDevice(ink::Device(d));
  }
  QMetaObject::invokeMethod(
      link_, [] {}, Qt::BlockingQueuedConnection);  // closes ran
  emulators_[0].reset();
  emulators_[1].reset();
  emulator_button_->setText(tr("Start emulator"));
  updateEnabled();
}

ink::hw::PtyEmulator* HardwareDock::emulator(ink::Device d) const {
  return emulators_[int(d)].get();
}

void HardwareDock::setPortPath(ink::Device d, const QString& path) {
  ui(d).port->setEditText(path);
}

void HardwareDock::connectDevice(ink::Device d) {
  const int i = int(d);
  if (connected_[i] || connecting_[i] || streaming_) return;
  if (d == ink::Device::Pump && rig_ == ink::RigProfile::Grbl) return;
  QString path = ui(d).port->currentText();
  const int sp = path.indexOf(" - ");
  if (sp > 0) path = path.left(sp);
  if (path.isEmpty()) {
    emit message(tr("Connect: no port for the %1").arg(device_name(i)));
    return;
  }
  QDir().mkpath(log_dir_);
  const QString log_path =
      log_path_.isEmpty() || (!connected_[0] && !connected_[1])
          ? log_dir_ + "/session-" +
                QDateTime::currentDateTimeUtc().toString("yyyyMMddTHHmmsszzzZ") + ".log"
          : log_path_;
  const QString banner =
      d == ink::Device::Pump ? "InkPump" : (rig_ == ink::RigProfile::Grbl ? "Grbl" : "InkArm");
  connecting_[i] = true;
  ui(d).state->setText(tr("connecting..."));
  updateEnabled();
  QMetaObject::invokeMethod(link_, "open", Qt::QueuedConnection, Q_ARG(int, i),
                            Q_ARG(QString, path), Q_ARG(int, ui(d).baud->currentData().toInt()),
                            Q_ARG(QString, banner), Q_ARG(int, int(rig_)), Q_ARG(QString, log_path),
                            Q_ARG(ink::hw::StreamerOptions, streamer_options_));
}

void HardwareDock::disconnectDevice(ink::Device d) {
  if (streaming_) abort();
  QMetaObject::invokeMethod(link_, "close", Qt::QueuedConnection, Q_ARG(int, int(d)),
                            Q_ARG(QString, tr("disconnected by the operator")));
}

void HardwareDock::connectAll() {
  connectDevice(ink::Device::Arm);
  if (rig_ == ink::RigProfile::ArmAndPump) connectDevice(ink::Device::Pump);
}

void HardwareDock::disconnectAll() {
  disconnectDevice(ink::Device::Arm);
  disconnectDevice(ink::Device::Pump);
}

bool HardwareDock::isConnected(ink::Device d) const {
  return connected_[int(d)];
}

bool HardwareDock::rigConnected() const {
  return connected_[0] && (rig_ == ink::RigProfile::Grbl || connected_[1]);
}

QString HardwareDock::sessionLogPath() const {
  return log_path_;
}

void HardwareDock::setPlanForSend(const ink::DrawingPlan& plan, bool sendable,
                                  const QString& reason) {
  plan_ = plan;
  plan_sendable_ = sendable;
  plan_reason_ = reason;
  program_ = {};
  program_problem_.clear();
  if (sendable) {
    // Checked here as well: only an approved, unchanged, valid plan becomes a program.
    ink::ProgramOptions po;
    po.rig = rig_;
    if (ink::approval_state(plan) != ink::ApprovalState::Valid) {
      program_problem_ = tr("the approval does not match the plan's hash");
    } else {
      const auto issues = ink::validate_plan(plan, {}, po);
      if (!issues.empty()) {
        program_problem_ =
            tr("invalid for this rig: %1").arg(QString::fromStdString(ink::format_issues(issues)));
      } else {
        try {
          program_ = ink::make_program(plan, po);
        } catch (const ink::Error& e) {
          program_problem_ = QString::fromStdString(e.what());
        }
      }
    }
  }
  if (!streaming_ && !(sendable && program_problem_.isEmpty())) {
    // The plan this fault happened on is no longer the one to resume.
    resume_from_ = -1;
    updateFaultUi();
  }
  updateEnabled();
}

bool HardwareDock::canSend(QString* why) const {
  QString r = blocker();
  if (r.isEmpty() && resume_from_ >= 0)
    r = tr("the stopped stream can be resumed from line %1 (or press Start over)")
            .arg(resume_from_);
  if (why) *why = r;
  return r.isEmpty();
}

QString HardwareDock::blocker() const {
  QString r;
  if (streaming_)
    r = tr("streaming");
  else if (!plan_sendable_)
    r = plan_reason_.isEmpty() ? tr("no approved plan") : plan_reason_;
  else if (!program_problem_.isEmpty())
    r = program_problem_;
  else if (!rigConnected())
    r = rig_ == ink::RigProfile::Grbl ? tr("connect the GRBL controller")
                                      : tr("connect the arm and the pump");
  return r;
}

void HardwareDock::send() {
  if (!canSend()) return;
  startStream(0);
}

void HardwareDock::startStream(long from) {
  streaming_ = true;
  stream_from_ = from;
  stream_total_ = static_cast<long>(program_.lines.size());
  stream_clock_.start();
  resume_from_ = -1;
  updateFaultUi();
  progress_->setRange(0, int(stream_total_));
  progress_->setValue(int(from));
  progress_label_->setText(tr("starting at line %1 of %2").arg(from).arg(stream_total_));
  updateEnabled();
  emit streamStarted(from, stream_total_);
  QMetaObject::invokeMethod(
      link_, "stream", Qt::QueuedConnection, Q_ARG(ink::MachineProgram, program_),
      Q_ARG(QString, QString::fromStdString(plan_.approval.hash)), Q_ARG(long, from));
}

void HardwareDock::pause() {
  if (!streaming_) return;
  link_->requestRealtime('!');
  progress_label_->setText(progress_label_->text() + tr("  - paused (feed hold)"));
  emit message(tr("Feed hold sent"));
}

void HardwareDock::resume() {
  if (!streaming_) return;
  link_->requestRealtime('~');
  emit message(tr("Cycle resume sent"));
}

void HardwareDock::abort() {
  if (!streaming_) return;
  link_->requestCancel();
  emit message(tr("Abort requested"));
}

void HardwareDock::estop() {
  if (!connected_[0] && !connected_[1] && !streaming_) return;
  link_->requestEstop();
  emit message(tr("E-STOP"));
}

void HardwareDock::resumeFromFault(bool confirmed) {
  if (resume_from_ < 0 || streaming_) return;
  const QString why = blocker();
  if (!why.isEmpty()) {
    emit message(tr("Cannot resume: %1").arg(why));
    return;
  }
  if (!confirmed) {
    const QString line = resume_from_ < long(program_.lines.size())
                             ? QString::fromStdString(program_.lines[resume_from_].text)
                             : QString();
    const auto answer = QMessageBox::question(
        this, tr("Resume the stream"),
        tr("Resume from program line %1 (\"%2\")?\n\nBoth devices were reset: they are unlocked "
           "($X), the modal state and the pump are restored, then the stream continues. Lines "
           "acknowledged but still queued at the reset were not executed; after an alarm the "
           "position may be lost (re-home if the rig needs it). Check the rig first.")
            .arg(resume_from_)
            .arg(line),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
    if (answer != QMessageBox::Yes) return;
  }
  startStream(resume_from_);
}

void HardwareDock::sendConsole(ink::Device d, const QString& line) {
  if (!connected_[int(d)] || streaming_) return;
  ui(d).console->appendPlainText("> " + line);
  QMetaObject::invokeMethod(link_, "console", Qt::QueuedConnection, Q_ARG(int, int(d)),
                            Q_ARG(QString, line));
}

void HardwareDock::onProgress(long acked, long total) {
  if (!streaming_) return;
  progress_->setRange(0, int(std::max(1L, total)));
  progress_->setValue(int(std::clamp(acked, 0L, total)));
  const double el = stream_clock_.elapsed() / 1000.0;
  QString step;
  if (acked > 0 && acked <= long(program_.lines.size())) {
    const int s = program_.lines[std::size_t(acked - 1)].step;
    if (s >= 0 && s < int(plan_.steps.size())) {
      const auto& ps = plan_.steps[std::size_t(s)];
      step = ps.kind == ink::PlanStep::Kind::Stroke
                 ? tr("step %1 (stroke %2)").arg(s).arg(QString::fromStdString(ps.stroke.circuit))
                 : tr("step %1 (pick %2)").arg(s).arg(QString::fromStdString(ps.pick_place.object));
    }
  }
  ink::MachineProgram rest;
  rest.lines.assign(program_.lines.begin() + std::clamp(acked, 0L, total), program_.lines.end());
  const double left = ink::estimate_duration(rest);
  progress_label_->setText(tr("line %1 of %2 %3 - %4 s elapsed, about %5 s left")
                               .arg(acked)
                               .arg(total)
                               .arg(step.isEmpty() ? QString() : "- " + step)
                               .arg(el, 0, 'f', 1)
                               .arg(left, 0, 'f', 0));
}

void HardwareDock::onFinished(const ink::hw::StreamReport& r) {
  streaming_ = false;
  last_report_ = r;
  using S = ink::hw::StreamStatus;
  if (r.status == S::Done) {
    resume_from_ = -1;
    progress_->setValue(progress_->maximum());
    progress_label_->setText(tr("done: %1 lines in %2 s, every line acknowledged")
                                 .arg(r.last_acked + 1)
                                 .arg(r.seconds, 0, 'f', 1));
  } else if (r.status == S::Refused) {
    resume_from_ = -1;
    progress_label_->setText(tr("refused: %1").arg(QString::fromStdString(r.message)));
  } else {
    resume_from_ = r.resume_from();
  }
  updateFaultUi();
  updateEnabled();
  emit message(
      tr("Stream %1: %2").arg(ink::hw::to_string(r.status), QString::fromStdString(r.message)));
  emit streamFinished(r);
}

void HardwareDock::updateFaultUi() {
  if (!last_report_ || resume_from_ < 0) {
    fault_label_->hide();
    resume_fault_button_->hide();
    start_over_button_->hide();
    return;
  }
  const ink::hw::StreamReport& r = *last_report_;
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
  fault_label_->setText(what + "\n" + tr("Pump forced off, both devices reset. ") + last + done);
  fault_label_->show();
  resume_fault_button_->setText(tr("Resume from line %1...").arg(resume_from_));
  resume_fault_button_->show();
  start_over_button_->show();
}

void HardwareDock::updateEnabled() {
  const bool any = connected_[0] || connected_[1];
  for (int d = 0; d < 2; ++d) {
    DeviceUi& u = *ui_[d];
    u.connect->setText(connected_[d] ? tr("Disconnect") : tr("Connect"));
    u.connect->setEnabled(!connecting_[d] && !streaming_);
    u.port->setEnabled(!connected_[d] && !connecting_[d]);
    u.baud->setEnabled(!connected_[d] && !connecting_[d]);
    u.input->setEnabled(connected_[d] && !streaming_);
  }
  rig_combo_->setEnabled(!any && !streaming_ && !connecting_[0] && !connecting_[1]);
  connect_all_->setText(any ? tr("Disconnect all") : tr("Connect all"));
  connect_all_->setEnabled(!streaming_);
  emulator_button_->setEnabled(!streaming_);
  estop_button_->setVisible(any || streaming_);
  estop_action_->setEnabled(any || streaming_);
  QString why;
  const bool ok = canSend(&why);
  send_button_->setEnabled(ok);
  send_action_->setEnabled(ok);
  send_reason_->setText(ok || streaming_ ? QString() : tr("Send disabled: %1").arg(why));
  send_reason_->setVisible(!ok && !streaming_);
  pause_button_->setEnabled(streaming_);
  resume_button_->setEnabled(streaming_);
  abort_button_->setEnabled(streaming_);
  resume_fault_button_->setEnabled(!streaming_ && resume_from_ >= 0 && blocker().isEmpty());
  start_over_button_->setEnabled(!streaming_ && resume_from_ >= 0);
}

void HardwareDock::onStatus(int device, const QString& state, const QString& pos) {
  DeviceUi& u = *ui_[device];
  u.state->setText(state);
  const bool alarm = state.startsWith("Alarm");
  const bool hold = state.startsWith("Hold");
  u.state->setStyleSheet(alarm  ? "color:#c62828;font-weight:bold;"
                         : hold ? "color:#b26a00;font-weight:bold;"
                                : "");
  u.pos->setText(pos);
}

void HardwareDock::onConsole(int device, const QString& text) {
  ui_[device]->console->appendPlainText("< " + text);
}

void HardwareDock::tailSessionLog() {
  if (log_path_.isEmpty()) return;
  QFile f(log_path_);
  if (!f.open(QIODevice::ReadOnly)) return;
  if (f.size() < log_offset_) log_offset_ = 0;
  if (f.size() == log_offset_) return;
  f.seek(log_offset_);
  QByteArray data = f.read(std::min<qint64>(f.size() - log_offset_, 1 << 20));
  const int nl = data.lastIndexOf('\n');
  if (nl < 0) return;
  data.truncate(nl);
  log_offset_ += nl + 1;
  QScrollBar* bar = log_view_->verticalScrollBar();
  const bool follow = bar->value() >= bar->maximum() - 2;  // the operator did not scroll up
  log_view_->appendPlainText(QString::fromUtf8(data));
  if (follow)  // after the layout caught up with the new lines
    QTimer::singleShot(0, log_view_, [v = log_view_] {
      v->verticalScrollBar()->setValue(v->verticalScrollBar()->maximum());
      v->horizontalScrollBar()->setValue(0);
    });
}

bool HardwareDock::eventFilter(QObject* obj, QEvent* ev) {
  // A modal dialog (the resume confirmation, the approval's name) blocks the Esc shortcut and
  // the button: Esc still reaches the devices (and closes the dialog as usual).
  if (ev->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(ev)->key() == Qt::Key_Escape &&
      QApplication::activeModalWidget() && obj->isWidgetType() &&
      static_cast<QWidget*>(obj)->window() == QApplication::activeModalWidget() &&
      estop_action_->isEnabled()) {
    // The same key event passes here once per widget it propagates to: act once.
    const auto* k = static_cast<QKeyEvent*>(ev);
    if (k != last_esc_ || k->timestamp() != last_esc_time_) estop();
    last_esc_ = k;
    last_esc_time_ = k->timestamp();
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

#include "hardware_dock.moc"
