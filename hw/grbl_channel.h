#pragma once
// One GRBL-protocol serial endpoint (host side) over a QIODevice: startup banner handshake,
// line sending by character counting (127-byte budget) or send-response, real-time bytes,
// reply parsing into events. Blocking, single-thread use: the thread that owns the device.

#include <QIODevice>
#include <chrono>
#include <deque>
#include <string>

#include "hw/grbl_reply.h"
#include "hw/session_log.h"

namespace ink::hw {

/// How lines are paced.
enum class StreamMode {
  CharacterCounting,  ///< keep up to rx_budget bytes of unacknowledged lines in flight
  SendResponse,       ///< one line at a time, wait for its ok/error
};

/// Settings of one endpoint.
struct ChannelOptions {
  std::string name = "arm";                         ///< device name in logs and reports
  StreamMode mode = StreamMode::CharacterCounting;  ///< line pacing
  int rx_budget = 127;                              ///< GRBL's usable serial receive buffer
  int banner_timeout_ms = 2500;  ///< an Uno's bootloader takes about 1.5 s after the reset on open
  /// Accepted starts of the banner, separated by '|' ("InkArm", "InkPump|Grbl"...), empty = any.
  std::string banner_prefix;
};

/// A reply, with the id of the line it acknowledges (ok/error only, else -1).
struct ChannelEvent {
  GrblReply reply;        ///< the parsed line
  long line_id = -1;      ///< id given to send_line() (-2 for preamble lines)
  std::string line_text;  ///< the acknowledged line
  bool expected = false;  ///< Banner only: the answer to a soft reset this host sent
};

/// Host side of one device.
class GrblChannel {
 public:
  /// Wraps a device just opened (input the OS buffered before is discarded); `log` (may be
  /// null) receives every byte.
  GrblChannel(QIODevice* io, ChannelOptions options, SessionLog* log);

  /// Waits for the startup banner; when none arrives in time sends a soft reset (0x18) and waits
  /// once more; then asks '?' for the controller's state (state()). Returns false with a reason
  /// when no banner (or the wrong one) or no status arrives; every refusal is noted in the log.
  bool handshake(std::string* error);
  /// Sends '?' and waits up to `timeout_ms` for the status report; its state ("Idle", "Alarm"...)
  /// is returned and kept in state(). Empty when none came.
  std::string query_state(int timeout_ms);
  /// The state of the last status report seen by handshake() / query_state().
  const std::string& state() const { return state_; }
  /// The banner the device printed at the handshake.
  const std::string& banner() const { return banner_; }
  /// Waits until every soft reset this host sent has been answered by a banner; when that
  /// does not happen in time sends one more reset and waits again. False when it never does.
  bool settle(std::string* error);
  /// Whether a line of `text` (newline added) may be sent now under the streaming mode.
  bool can_send(const std::string& text) const;
  /// Sends one line (the newline is added) and remembers it under `id`.
  void send_line(const std::string& text, long id);
  /// Sends one real-time byte (? ! ~ 0x18) immediately.
  void send_realtime(char c);
  /// Sends a line outside the counted stream (fault handling: "M5"), not tracked.
  void send_untracked(const std::string& text);
  /// Waits up to `wait_ms` for input, reads all of it and queues events. False when the
  /// device is gone (hang-up, read error).
  bool poll(int wait_ms);
  /// Pops the oldest event; false when none.
  bool take_event(ChannelEvent* event);
  /// Forgets lines in flight and queued events (after a reset the device forgot them too).
  void forget();
  /// Lines sent and not yet acknowledged.
  std::size_t outstanding() const { return inflight_.size(); }
  /// Bytes of those lines.
  std::size_t outstanding_bytes() const { return inflight_bytes_; }
  /// False after a disconnect.
  bool connected() const { return connected_; }
  /// The device name.
  const std::string& name() const { return o_.name; }
  /// When the last byte arrived (or the channel was created).
  std::chrono::steady_clock::time_point last_rx() const { return last_rx_; }

 private:
  struct InFlight {
    long id;
    std::size_t bytes;
    std::string text;
  };
  void write(const std::string& bytes);
  bool wait_banner(int timeout_ms, std::string* banner);
  bool wait_settled(int timeout_ms);

  QIODevice* io_;
  ChannelOptions o_;
  SessionLog* log_;
  std::deque<InFlight> inflight_;
  std::size_t inflight_bytes_ = 0;
  std::string partial_;
  std::deque<ChannelEvent> events_;
  bool connected_ = true;
  int expected_banners_ = 0;  ///< soft resets sent and not yet answered
  std::string state_;
  std::string banner_;
  std::chrono::steady_clock::time_point last_rx_;
};

}  // namespace ink::hw
