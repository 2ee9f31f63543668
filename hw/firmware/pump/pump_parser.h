#pragma once
// Pump firmware core: the GRBL-style line parser and pump state machine of the Arduino Uno
// peristaltic-pump sketch (pump.ino). Plain C++ without the standard library, heap or
// exceptions, so the same file builds with avr-g++ for the board and with g++ for unit tests.
//
// Protocol (docs/hardware.md): lines "M3 S<0..1000>" (pump on at that rate), "M5" (off),
// "$X", "$I", empty -> "ok"; anything else -> "error:N" (GRBL codes). Real-time bytes: '?'
// status "<Idle|FS:0,S>" (or Run/Hold), '!' hold (pump paused), '~' resume, 0x18 soft reset
// (pump off, banner). Watchdog: 2 s without any byte from the host while pumping stops the pump.

#include <stdint.h>

namespace inkpump {

/// Receives text for the host (whole lines including "\r\n").
typedef void (*WriteFn)(void* context, const char* text);

/// Line parser and pump state; no I/O of its own.
class PumpParser {
 public:
  static const uint8_t kLineMax = 80;        ///< GRBL's LINE_BUFFER_SIZE (79 characters + NUL)
  static const uint32_t kWatchdogMs = 2000;  ///< host silence that stops a running pump
  static const uint16_t kMaxRate = 1000;     ///< S value of full speed

  /// `write` receives every reply; `context` is passed back to it.
  PumpParser(WriteFn write, void* context);
  /// Power-on / soft reset: pump off, buffers cleared, banner sent.
  void reset();
  /// One byte from the host at time `now_ms`.
  void feed(char c, uint32_t now_ms);
  /// Periodic check (watchdog) at time `now_ms`.
  void tick(uint32_t now_ms);
  /// PWM duty for the pump driver, 0..255 (0 when off or held).
  uint8_t pwm() const;
  /// Commanded rate (S), 0 when off.
  uint16_t rate() const { return rate_; }
  /// True while a feed hold pauses the pump.
  bool held() const { return held_; }

 private:
  void line_done();
  void execute();
  void reply_error(uint8_t code);
  void status();
  void say(const char* s);

  WriteFn write_;
  void* context_;
  char line_[kLineMax];
  uint8_t len_ = 0;
  bool overflow_ = false;
  bool comment_ = false;
  uint16_t rate_ = 0;
  bool held_ = false;
  uint32_t last_rx_ms_ = 0;
};

}  // namespace inkpump
