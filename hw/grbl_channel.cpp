#include "hw/grbl_channel.h"

#include <QSerialPort>

#include "core/util/log.h"

namespace ink::hw {

using Clock = std::chrono::steady_clock;

GrblChannel::GrblChannel(QIODevice* io, ChannelOptions options, SessionLog* log)
    : io_(io), o_(std::move(options)), log_(log), last_rx_(Clock::now()) {
  // Whatever the OS buffered before the port was opened (an earlier session's last replies) is
  // stale; the banner of the reset-on-open comes later (an Uno's bootloader takes ~1.5 s).
  if (auto* sp = qobject_cast<QSerialPort*>(io_)) sp->clear(QSerialPort::Input);
}

void GrblChannel::write(const std::string& bytes) {
  if (!connected_) return;
  if (log_) log_->sent(o_.name, bytes);
  if (io_->write(bytes.data(), static_cast<qint64>(bytes.size())) < 0) {
    connected_ = false;
    return;
  }
  if (auto* sp = qobject_cast<QSerialPort*>(io_)) sp->flush();
}

bool GrblChannel::can_send(const std::string& text) const {
  if (o_.mode == StreamMode::SendResponse) return inflight_.empty();
  return inflight_bytes_ + text.size() + 1 <= static_cast<std::size_t>(o_.rx_budget);
}

void GrblChannel::send_line(const std::string& text, long id) {
  inflight_.push_back({id, text.size() + 1, text});
  inflight_bytes_ += text.size() + 1;
  write(text + "\n");
}

void GrblChannel::send_realtime(char c) {
  if (c == 0x18 && connected_) ++expected_banners_;
  write(std::string(1, c));
}

void GrblChannel::send_untracked(const std::string& text) {
  write(text + "\n");
}

void GrblChannel::forget() {
  if (!partial_.empty() && log_) log_->received(o_.name, partial_);  // every byte is logged
  inflight_.clear();
  inflight_bytes_ = 0;
  events_.clear();
  partial_.clear();
}

bool GrblChannel::poll(int wait_ms) {
  if (!connected_) return false;
  auto* sp = qobject_cast<QSerialPort*>(io_);
  if (io_->bytesAvailable() == 0) io_->waitForReadyRead(wait_ms);
  if (sp && sp->error() == QSerialPort::ResourceError) {
    connected_ = false;
    if (log_) log_->note(o_.name, "disconnected: " + sp->errorString().toStdString());
    return false;
  }
  if (!io_->isOpen()) {
    connected_ = false;
    return false;
  }
  const QByteArray data = io_->readAll();
  if (data.isEmpty()) return true;
  last_rx_ = Clock::now();
  partial_.append(data.constData(), static_cast<std::size_t>(data.size()));
  std::size_t start = 0;
  for (;;) {
    const auto nl = partial_.find('\n', start);
    if (nl == std::string::npos) break;
    const std::string raw = partial_.substr(start, nl + 1 - start);
    start = nl + 1;
    if (log_) log_->received(o_.name, raw);
    ChannelEvent ev;
    ev.reply = GrblReply::parse(raw);
    if (ev.reply.kind == GrblReply::Kind::Empty) continue;
    if (ev.reply.kind == GrblReply::Kind::Banner && expected_banners_ > 0) {
      --expected_banners_;
      ev.expected = true;
    }
    if (ev.reply.kind == GrblReply::Kind::Ok || ev.reply.kind == GrblReply::Kind::Error) {
      if (inflight_.empty()) {
        ev.reply.kind = GrblReply::Kind::Garbled;  // a reply nobody asked for: out of sync
      } else {
        ev.line_id = inflight_.front().id;
        ev.line_text = inflight_.front().text;
        inflight_bytes_ -= inflight_.front().bytes;
        inflight_.pop_front();
      }
    }
    events_.push_back(ev);
  }
  partial_.erase(0, start);
  if (partial_.size() > 256) {  // no line ending in sight: garbage on the wire
    if (log_) log_->received(o_.name, partial_);
    ChannelEvent ev;
    ev.reply = GrblReply::parse(partial_);
    ev.reply.kind = GrblReply::Kind::Garbled;
    events_.push_back(ev);
    partial_.clear();
  }
  return true;
}

bool GrblChannel::take_event(ChannelEvent* event) {
  if (events_.empty()) return false;
  *event = events_.front();
  events_.pop_front();
  return true;
}

bool GrblChannel::wait_banner(int timeout_ms, std::string* banner) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (Clock::now() < deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (!poll(static_cast<int>(std::max<long>(1, std::min<long>(left.count(), 50))))) return false;
    ChannelEvent ev;
    while (take_event(&ev))
      if (ev.reply.kind == GrblReply::Kind::Banner) {
        *banner = ev.reply.text;
        return true;
      }
  }
  return false;
}

bool GrblChannel::wait_settled(int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (expected_banners_ > 0 && Clock::now() < deadline) {
    if (!poll(5)) return false;
    ChannelEvent ev;
    while (take_event(&ev)) {
    }
  }
  return expected_banners_ == 0;
}

bool GrblChannel::settle(std::string* error) {
  bool ok = wait_settled(o_.banner_timeout_ms);
  if (!ok && connected_) {
    expected_banners_ = 0;
    send_realtime(0x18);
    ok = wait_settled(o_.banner_timeout_ms);
  }
  if (!ok && error)
    *error = o_.name + (connected_ ? ": no banner after a soft reset" : ": disconnected");
  forget();
  return ok;
}

std::string GrblChannel::query_state(int timeout_ms) {
  send_realtime('?');
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (Clock::now() < deadline) {
    if (!poll(5)) return "";
    ChannelEvent ev;
    while (take_event(&ev))
      if (ev.reply.kind == GrblReply::Kind::Status) {
        state_ = ev.reply.state;
        return state_;
      }
  }
  return "";
}

bool GrblChannel::handshake(std::string* error) {
  auto refuse = [&](const std::string& why) {
    if (log_) log_->note(o_.name, "handshake refused: " + why);
    if (error) *error = why;
    return false;
  };
  std::string banner;
  bool got = wait_banner(o_.banner_timeout_ms, &banner);
  if (!got && connected_) {
    if (log_) log_->note(o_.name, "no banner after open: sending soft reset");
    send_realtime(0x18);
    got = wait_banner(o_.banner_timeout_ms, &banner);
  }
  expected_banners_ = 0;
  if (!got)
    return refuse(o_.name + ": no startup banner (is it a GRBL device? wrong port or baud?)");
  bool accepted = o_.banner_prefix.empty();
  for (std::size_t a = 0; !accepted && a <= o_.banner_prefix.size();) {
    std::size_t b = o_.banner_prefix.find('|', a);
    if (b == std::string::npos) b = o_.banner_prefix.size();
    const std::string want = o_.banner_prefix.substr(a, b - a);
    accepted = !want.empty() && banner.rfind(want, 0) == 0;
    a = b + 1;
  }
  if (!accepted) {
    std::string want = o_.banner_prefix;
    for (char& c : want)
      if (c == '|') c = '/';
    return refuse(o_.name + ": unexpected device \"" + SessionLog::escape(banner) + "\" (want " +
                  want + ")");
  }
  banner_ = banner;
  forget();  // start-up chatter before the banner; later [MSG:...] lines are ignored anyway
  if (query_state(o_.banner_timeout_ms).empty())
    return refuse(o_.name + ": no status report in answer to '?' after the banner \"" +
                  SessionLog::escape(banner) + "\"");
  forget();
  if (log_) log_->note(o_.name, "connected to \"" + banner + "\", state " + state_);
  log(LogLevel::Info, o_.name + ": connected to \"" + banner + "\", state " + state_);
  return true;
}

}  // namespace ink::hw
