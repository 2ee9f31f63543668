#include "pump_parser.h"

namespace inkpump {

namespace {

void utoa10(uint32_t v, char* out) {
  char tmp[11];
  uint8_t n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v && n < sizeof tmp);
  for (uint8_t i = 0; i < n; ++i) out[i] = tmp[n - 1 - i];
  out[n] = 0;
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

}  // namespace

PumpParser::PumpParser(WriteFn write, void* context) : write_(write), context_(context) {}

void PumpParser::say(const char* s) {
  write_(context_, s);
}

void PumpParser::reset() {
  len_ = 0;
  overflow_ = false;
  comment_ = false;
  rate_ = 0;
  held_ = false;
  say("\r\nInkPump 1.0 ['$' for help]\r\n");
}

uint8_t PumpParser::pwm() const {
  if (held_ || rate_ == 0) return 0;
  return static_cast<uint8_t>((static_cast<uint32_t>(rate_) * 255u + kMaxRate / 2) / kMaxRate);
}

void PumpParser::status() {
  char buf[40];
  const char* state = held_ ? "Hold:0" : "Idle";
  uint8_t n = 0;
  buf[n++] = '<';
  for (const char* p = state; *p; ++p) buf[n++] = *p;
  const char* fs = "|FS:0,";
  for (const char* p = fs; *p; ++p) buf[n++] = *p;
  utoa10(rate_, buf + n);
  while (buf[n]) ++n;
  buf[n++] = '>';
  buf[n++] = '\r';
  buf[n++] = '\n';
  buf[n] = 0;
  say(buf);
}

void PumpParser::reply_error(uint8_t code) {
  char buf[16] = "error:";
  utoa10(code, buf + 6);
  uint8_t n = 6;
  while (buf[n]) ++n;
  buf[n++] = '\r';
  buf[n++] = '\n';
  buf[n] = 0;
  say(buf);
}

void PumpParser::feed(char c, uint32_t now_ms) {
  last_rx_ms_ = now_ms;
  switch (c) {  // real-time bytes act at once, outside the line
    case '?':
      status();
      return;
    case '!':
      held_ = rate_ > 0 || held_;
      return;
    case '~':
      held_ = false;
      return;
    case 0x18:
      reset();
      return;
    default:
      break;
  }
  if (c == '\n' || c == '\r') {
    line_done();
    return;
  }
  if (comment_) {
    if (c == ')') comment_ = false;
    return;
  }
  if (c == '(') {
    comment_ = true;
    return;
  }
  if (c == ' ' || c == '\t') return;
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  if (len_ + 1 >= kLineMax) {
    overflow_ = true;
    return;
  }
  line_[len_++] = c;
}

void PumpParser::line_done() {
  line_[len_] = 0;
  if (overflow_)
    reply_error(11);  // line overflow
  else
    execute();
  len_ = 0;
  overflow_ = false;
  comment_ = false;
}

void PumpParser::execute() {
  const char* p = line_;
  if (*p == 0) {
    say("ok\r\n");
    return;
  }
  if (*p == '$') {
    if (p[1] == 'X' && p[2] == 0) {
      say("ok\r\n");
    } else if (p[1] == 'I' && p[2] == 0) {
      say("[VER:1.0.inkpump]\r\nok\r\n");
    } else {
      reply_error(3);  // invalid $ statement
    }
    return;
  }
  bool m3 = false, m5 = false, has_s = false;
  uint32_t s = 0;
  while (*p) {
    const char letter = *p++;
    if (letter < 'A' || letter > 'Z') {
      reply_error(1);  // expected command letter
      return;
    }
    if (!is_digit(*p) && *p != '.') {
      reply_error(2);  // bad number format
      return;
    }
    uint32_t v = 0;
    bool frac = false;
    while (is_digit(*p) || *p == '.') {
      if (*p == '.')
        frac = true;
      else if (!frac && v < 100000)
        v = v * 10 + static_cast<uint32_t>(*p - '0');
      ++p;
    }
    if (letter == 'M' && v == 3)
      m3 = true;
    else if (letter == 'M' && v == 5)
      m5 = true;
    else if (letter == 'S') {
      has_s = true;
      s = v;
    } else if (letter == 'N') {
      // line number: ignored
    } else {
      reply_error(20);  // unsupported command
      return;
    }
  }
  if (m3 && m5) {
    reply_error(21);  // modal group violation
    return;
  }
  if (m3) rate_ = static_cast<uint16_t>(has_s ? (s > kMaxRate ? kMaxRate : s) : rate_);
  if (m5) {
    rate_ = 0;
    held_ = false;
  }
  say("ok\r\n");
}

void PumpParser::tick(uint32_t now_ms) {
  if (rate_ > 0 && now_ms - last_rx_ms_ >= kWatchdogMs) {
    rate_ = 0;
    held_ = false;
    say("[MSG:Pump watchdog: host silent, pump off]\r\n");
  }
}

}  // namespace inkpump
