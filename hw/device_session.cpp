#include "hw/device_session.h"

#include <QDateTime>
#include <QDir>
#include <QElapsedTimer>
#include <QSerialPort>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>

#include "core/util/error.h"
#include "hw/grbl_channel.h"
#include "hw/grbl_reply.h"
#include "hw/serial_port.h"
#include "hw/session_log.h"

namespace ink::hw {

namespace {

const char* device_name(int d) {
  return d == 0 ? "arm" : "pump";
}

/// Status period while idle.
constexpr int kIdlePollMs = 250;
/// Shortest interval between two progress signals (the last one always goes out).
constexpr int kProgressEveryMs = 50;

/// A QIODevice in front of a serial port: the streamer and the channels use it like the port,
/// while it (1) sees every received line (live state and position during a stream) and (2) lets
/// another thread queue real-time bytes (feed hold / resume), which go out at the next read or
/// write, that is within the streamer's 5 ms poll. A hang-up of the port closes it, which the
/// channel reports as a disconnect.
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
  SessionLog* log = nullptr;  ///< where injected bytes are logged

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

/// The status of a report line ("<Idle|MPos:1.000,2.000,0.000|FS:0,0>").
DeviceStatus status_of(const GrblReply& r) {
  DeviceStatus s;
  s.state = QString::fromStdString(r.state);
  for (const char* key : {"MPos:", "WPos:"}) {
    const auto p = r.text.find(key);
    if (p == std::string::npos) continue;
    double v[3];
    if (std::sscanf(r.text.c_str() + p + 5, "%lf,%lf,%lf", &v[0], &v[1], &v[2]) == 3) {
      s.has_position = true;
      for (int i = 0; i < 3; ++i) s.position[i] = v[i];
      break;
    }
  }
  return s;
}

}  // namespace

bool is_motion_state(const QString& state) {
  return state == "Run" || state == "Jog" || state == "Home" || state.startsWith("Hold") ||
         state == "Door:2" || state == "Door:3";
}

/// The device thread: owns the serial ports, the session log and the streamer. Slots run in
/// the device thread (queued from DeviceSession); requestEstop / requestRealtime /
/// requestCancel are thread-safe.
class DeviceWorker : public QObject {
  Q_OBJECT

 public:
  DeviceWorker() {
    poll_ = new QTimer(this);
    poll_->setInterval(kIdlePollMs);
    connect(poll_, &QTimer::timeout, this, &DeviceWorker::idlePoll);
  }
  ~DeviceWorker() override { closeAll(); }

  /// E-STOP from any thread: the running stream's E-STOP request, and a queued one for idle.
  void requestEstop() {
    pending_estop_.store(true);
    {
      std::lock_guard<std::mutex> lock(streamer_mutex_);
      if (streaming_.load() && streamer_) streamer_->request_estop();
    }
    QMetaObject::invokeMethod(this, &DeviceWorker::estopNow, Qt::QueuedConnection);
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
    QMetaObject::invokeMethod(this, &DeviceWorker::flushAll, Qt::QueuedConnection);
  }
  /// Asks the running stream to stop (pump off, resets).
  void requestCancel() { cancel_.cancel(); }

 public slots:
  void open(int dev, const QString& path, int baud, const QString& banner, int rig,
            const QString& log_path, const ink::hw::StreamerOptions& options) {
    close(dev, QString());
    rig_ = rig;
    options_ = options;
    std::string err;
    std::unique_ptr<QSerialPort> sp = open_serial(path.toStdString(), baud, &err);
    if (!sp) {
      emit opened(dev, false, QString::fromStdString(err), QString());
      return;
    }
    if (!log_) {
      try {
        log_ = std::make_unique<SessionLog>(log_path.toStdString());
      } catch (const ink::Error& e) {
        emit opened(dev, false, QString::fromStdString(e.what()), QString());
        return;
      }
      emit logStarted(QString::fromStdString(log_->path()));
    }
    sp->clear(QSerialPort::Input);  // an earlier session's last replies are stale
    auto tap = std::make_unique<TapDevice>(sp.get(), device_name(dev),
                                           [this, dev](const std::string& l) { onLine(dev, l); });
    tap->log = log_.get();
    ChannelOptions co = dev == 0 ? options_.arm : options_.pump;
    co.banner_prefix = banner.toStdString();
    blocking_ = true;
    GrblChannel channel(tap.get(), co, log_.get());
    const bool ok = channel.handshake(&err);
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
    if (!poll_->isActive()) poll_->start();
    emit opened(dev, true, QString::fromStdString(channel.banner()), QString());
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
    StreamReport rep;
    rep.last_acked = from - 1;
    rep.last_done = from - 1;
    if (!ensureStreamer()) {
      rep.status = StreamStatus::Refused;
      rep.message = "the rig's devices are not connected";
      emit finished(rep);
      return;
    }
    // Let console replies arrive first: an "ok" nobody in the streamer asked for is a fault.
    QElapsedTimer t;
    t.start();
    while ((ports_[0].console_pending > 0 || ports_[1].console_pending > 0) && t.elapsed() < 1500)
      for (int d = 0; d < 2; ++d)
        if (ports_[d].sp && ports_[d].sp->waitForReadyRead(10)) readIdle(d);
    cancel_.reset();
    const long total = static_cast<long>(program.lines.size());
    QElapsedTimer since_emit;
    streamer_->set_line_progress([&](long acked, long done) {
      if (since_emit.isValid() && since_emit.elapsed() < kProgressEveryMs) return;
      since_emit.start();
      emit progress(acked + 1, done + 1, total);
    });
    blocking_ = true;
    streaming_.store(true);
    if (pending_estop_.exchange(false)) {
      streamer_->estop();
      rep.status = StreamStatus::EStopped;
      rep.message = "E-STOP";
    } else {
      rep = streamer_->run(program, hash.toStdString(), from, &cancel_);
    }
    streamer_->set_line_progress({});
    streaming_.store(false);
    if (rep.status == StreamStatus::EStopped) pending_estop_.store(false);
    emit progress(rep.last_acked + 1, rep.last_done + 1, total);
    if (rep.status != StreamStatus::Done && rep.status != StreamStatus::Refused)
      askStates();  // the devices were reset: show what they say now
    blocking_ = false;
    // A device that hung up is gone: the operator reconnects it (then may resume).
    if (rep.fault == FaultKind::Disconnect)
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
      askStates();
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
    emit estopped();
  }

  void flushAll() {
    for (auto& p : ports_)
      if (p.tap) p.tap->flushPending();
  }

 signals:
  void opened(int dev, bool ok, const QString& message, const QString& unused);
  void closed(int dev, const QString& why);
  void status(int dev, const ink::hw::DeviceStatus& status);
  void consoleText(int dev, const QString& text);
  void progress(long acked, long done, long total);
  void finished(const ink::hw::StreamReport& report);
  void estopped();
  void logStarted(const QString& path);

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
    if (!streamer_)
      streamer_ = std::make_unique<ProgramStreamer>(
          ports_[0].tap.get(), pump ? ports_[1].tap.get() : nullptr, options_, log_.get());
    return true;
  }

  /// After the streamer reset the devices: waits for their banners and asks each for its
  /// state (the status reports reach the UI through onLine). A device that does not answer
  /// is shown as such.
  void askStates() {
    std::string err;
    if (streamer_->settle_and_query(&err)) return;
    if (log_) log_->note("host", "after the stop: " + err);
    for (int d = 0; d < 2; ++d)
      if (ports_[d].tap && err.rfind(device_name(d), 0) == 0) {
        DeviceStatus s;
        s.state = QStringLiteral("no answer");
        emit status(d, s);
      }
  }

  void idlePoll() {
    if (streaming_.load() || blocking_) return;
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
    const GrblReply r = GrblReply::parse(raw);
    if (r.kind == GrblReply::Kind::Status) {
      emit status(dev, status_of(r));
      if (!show_status_once_[dev]) return;
      show_status_once_[dev] = false;
    }
    if (r.kind == GrblReply::Kind::Empty) return;
    if (!blocking_) {  // idle: console replies (the channels log their own traffic)
      if (log_) log_->received(device_name(dev), raw);
      if ((r.kind == GrblReply::Kind::Ok || r.kind == GrblReply::Kind::Error) &&
          ports_[dev].console_pending > 0)
        --ports_[dev].console_pending;
    }
    if (streaming_.load() && r.kind == GrblReply::Kind::Ok) return;  // the stream's own acks
    emit consoleText(dev, QString::fromStdString(r.text));
  }

  Port ports_[2];
  std::unique_ptr<SessionLog> log_;
  std::mutex streamer_mutex_;  ///< guards streamer_ against requestEstop() from the GUI
  std::mutex taps_mutex_;      ///< guards the taps against requestRealtime()
  std::unique_ptr<ProgramStreamer> streamer_;
  int rig_ = int(ink::RigProfile::ArmAndPump);
  StreamerOptions options_;
  QTimer* poll_ = nullptr;
  bool blocking_ = false;  ///< a channel owns the bytes now (handshake, stream, E-STOP)
  bool show_status_once_[2] = {false, false};
  std::atomic<bool> streaming_{false};
  std::atomic<bool> pending_estop_{false};
  ink::CancelToken cancel_;
};

DeviceSession::DeviceSession(QObject* parent) : QObject(parent) {
  qRegisterMetaType<ink::Device>();
  qRegisterMetaType<DeviceStatus>();
  qRegisterMetaType<StreamReport>();
  qRegisterMetaType<MachineProgram>();
  qRegisterMetaType<StreamerOptions>();
  thread_ = new QThread(this);
  thread_->setObjectName("ink-devices");
  worker_ = new DeviceWorker;
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_->start();

  connect(worker_, &DeviceWorker::logStarted, this, [this](const QString& path) {
    log_path_ = path;
    emit logStarted(path);
  });
  connect(worker_, &DeviceWorker::opened, this,
          [this](int dev, bool ok, const QString& msg, const QString&) {
            opening_[dev] = false;
            open_[dev] = ok;
            banner_[dev] = ok ? msg : QString();
            emit opened(Device(dev), ok, msg);
          });
  connect(worker_, &DeviceWorker::closed, this, [this](int dev, const QString& why) {
    const bool was = open_[dev];
    open_[dev] = false;
    opening_[dev] = false;
    status_[dev] = {};
    banner_[dev].clear();
    if (was) emit closed(Device(dev), why);
  });
  connect(worker_, &DeviceWorker::status, this, [this](int dev, const DeviceStatus& s) {
    if (!open_[dev] && !opening_[dev]) return;  // a report that crossed the close
    status_[dev] = s;
    emit statusChanged(Device(dev), s);
  });
  connect(worker_, &DeviceWorker::consoleText, this,
          [this](int dev, const QString& text) { emit consoleText(Device(dev), text); });
  connect(worker_, &DeviceWorker::progress, this, [this](long acked, long done, long total) {
    if (!streaming_) return;
    emit progress(acked, done, total);
    setExecuted(done);
  });
  connect(worker_, &DeviceWorker::finished, this, [this](const StreamReport& r) {
    streaming_ = false;
    if (r.status == StreamStatus::Done) setExecuted(lines_);
    emit streamFinished(r);
  });
  connect(worker_, &DeviceWorker::estopped, this, &DeviceSession::estopped);
  log_dir_ = QDir::tempPath() + "/inkstudio-sessions";
}

DeviceSession::~DeviceSession() {
  if (streaming_) worker_->requestEstop();
  QMetaObject::invokeMethod(worker_, &DeviceWorker::closeAll, Qt::BlockingQueuedConnection);
  thread_->quit();
  thread_->wait();
}

void DeviceSession::setLogDir(const QString& dir) {
  log_dir_ = dir;
}

void DeviceSession::setStreamerOptions(const StreamerOptions& options) {
  options_ = options;
}

bool DeviceSession::setRig(RigProfile rig) {
  if (anyOpen() || opening_[0] || opening_[1] || streaming_) return rig == rig_;
  rig_ = rig;
  return true;
}

bool DeviceSession::rigOpen() const {
  return open_[0] && (rig_ == RigProfile::Grbl || open_[1]);
}

bool DeviceSession::inMotion() const {
  return streaming_ || is_motion_state(status_[0].state) || is_motion_state(status_[1].state);
}

void DeviceSession::open(Device device, const QString& path, int baud) {
  const int i = int(device);
  if (open_[i] || opening_[i] || streaming_) return;
  if (device == Device::Pump && rig_ == RigProfile::Grbl) return;
  QDir().mkpath(log_dir_);
  const QString log_path =
      log_path_.isEmpty() || !anyOpen()
          ? log_dir_ + "/session-" +
                QDateTime::currentDateTimeUtc().toString("yyyyMMddTHHmmsszzzZ") + ".log"
          : log_path_;
  // The arm needs the bridge's vendor codes; the pump's M3 S / M5 / $X are plain GRBL.
  const QString banner = device == Device::Pump     ? QString(kPumpBanners)
                         : rig_ == RigProfile::Grbl ? QString(kGrblBanners)
                                                    : QString(kArmBanners);
  opening_[i] = true;
  QMetaObject::invokeMethod(worker_, "open", Qt::QueuedConnection, Q_ARG(int, i),
                            Q_ARG(QString, path), Q_ARG(int, baud), Q_ARG(QString, banner),
                            Q_ARG(int, int(rig_)), Q_ARG(QString, log_path),
                            Q_ARG(ink::hw::StreamerOptions, options_));
}

void DeviceSession::close(Device device, const QString& why) {
  if (streaming_) cancel();
  QMetaObject::invokeMethod(worker_, "close", Qt::QueuedConnection, Q_ARG(int, int(device)),
                            Q_ARG(QString, why));
}

void DeviceSession::closeAll(const QString& why) {
  if (streaming_) cancel();
  for (int d = 0; d < 2; ++d) {
    QMetaObject::invokeMethod(worker_, "close", Qt::BlockingQueuedConnection, Q_ARG(int, d),
                              Q_ARG(QString, why));
    // Closed now: the worker's queued closed() finds nothing open any more.
    const bool was = open_[d];
    open_[d] = opening_[d] = false;
    status_[d] = {};
    banner_[d].clear();
    if (was) emit closed(Device(d), why);
  }
}

void DeviceSession::console(Device device, const QString& line) {
  if (!open_[int(device)] || streaming_) return;
  QMetaObject::invokeMethod(worker_, "console", Qt::QueuedConnection, Q_ARG(int, int(device)),
                            Q_ARG(QString, line));
}

void DeviceSession::stream(const MachineProgram& program, const std::string& approved_hash,
                           long from) {
  if (streaming_) return;
  streaming_ = true;
  // A resume of the same program keeps what is known executed; anything else starts again.
  if (from == 0 || approved_hash != motionHash_ || lines_ != long(program.lines.size())) {
    motion_ = plan_motion(program);
    motionHash_ = approved_hash;
    lines_ = static_cast<long>(program.lines.size());
    executed_ = -1;
    setExecuted(0);
  }
  QMetaObject::invokeMethod(
      worker_, "stream", Qt::QueuedConnection, Q_ARG(ink::MachineProgram, program),
      Q_ARG(QString, QString::fromStdString(approved_hash)), Q_ARG(long, from));
}

void DeviceSession::setExecuted(long lines) {
  if (lines <= executed_) return;  // a resume starts again below what was acknowledged
  executed_ = std::min(lines, lines_);
  // The moment line executed_ - 1 has run: the last key it leads to.
  double t = 0;
  for (const MotionKey& k : motion_) {
    if (k.line >= executed_) break;
    t = k.t;
  }
  if (executed_ >= lines_ && !motion_.empty()) t = motion_.back().t;
  emit executed(executed_, t);
}

void DeviceSession::estop() {
  worker_->requestEstop();
}

void DeviceSession::hold(bool held) {
  worker_->requestRealtime(held ? '!' : '~');
}

void DeviceSession::cancel() {
  worker_->requestCancel();
}

}  // namespace ink::hw

#include "device_session.moc"
