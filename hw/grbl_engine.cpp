#include "hw/grbl_engine.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ink::hw {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxLine = 79;

/// Words of one block after stripping spaces and comments.
struct Words {
  int error = 0;          ///< GRBL status code of a parse failure
  std::vector<int> g, m;  ///< G and M numbers (integer part; G4 etc.)
  bool has[26] = {};
  double v[26] = {};
  bool motion_word() const { return has['X' - 'A'] || has['Y' - 'A'] || has['Z' - 'A']; }
  bool has_m(int n) const { return std::find(m.begin(), m.end(), n) != m.end(); }
  bool has_g(int n) const { return std::find(g.begin(), g.end(), n) != g.end(); }
};

std::string strip(const std::string& raw) {
  std::string s;
  bool paren = false;
  for (char c : raw) {
    if (paren) {
      if (c == ')') paren = false;
      continue;
    }
    if (c == '(') {
      paren = true;
      continue;
    }
    if (c == ';') break;
    // GRBL's protocol.c drops whitespace and control characters, and '/' (block delete is not
    // supported), outside comments.
    if (static_cast<unsigned char>(c) <= ' ' || c == '/') continue;
    s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return s;
}

Words parse_words(const std::string& s) {
  Words w;
  std::size_t i = 0;
  while (i < s.size()) {
    const char letter = s[i];
    if (letter < 'A' || letter > 'Z') {
      w.error = 1;  // expected command letter
      return w;
    }
    ++i;
    const std::size_t start = i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    bool digits = false;
    while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.')) {
      digits = digits || s[i] != '.';
      ++i;
    }
    if (!digits) {
      w.error = 2;  // bad number format
      return w;
    }
    const double val = std::strtod(s.substr(start, i - start).c_str(), nullptr);
    if (letter == 'G') {
      w.g.push_back(static_cast<int>(val));
    } else if (letter == 'M') {
      w.m.push_back(static_cast<int>(val));
    } else {
      w.has[letter - 'A'] = true;
      w.v[letter - 'A'] = val;
    }
  }
  return w;
}

}  // namespace

const char* to_string(EmulatorProfile p) {
  switch (p) {
    case EmulatorProfile::Arm:
      return "arm";
    case EmulatorProfile::Pump:
      return "pump";
    case EmulatorProfile::Grbl:
      return "grbl";
  }
  return "?";
}

GrblEngine::GrblEngine(EngineOptions options) : o_(options) {}

void GrblEngine::put(const std::string& text) {
  out_ += text + "\r\n";
}

void GrblEngine::reset(double now) {
  rx_.clear();
  pending_.clear();
  planner_.clear();
  busy_ = false;
  busy_reply_.clear();
  run_ = Run::Idle;
  if (sleep_) alarm_ = true;  // GRBL re-initializes into an alarm state after sleep
  sleep_ = false;
  door_ = o_.door_switch_open;
  spindle_ = 0;
  feed_ovr_ = rapid_ovr_ = spindle_ovr_ = 100;  // overrides back to their defaults
  feed_ = 0;  // gc_init(): modal state back to defaults (G0 G21 G90 F0 S0)
  motion_mode_ = 0;
  block_done_ = 0;
  last_advance_ = now;
  last_rx_ = now;
  std::copy(pos_, pos_ + 3, planned_);
  switch (o_.profile) {
    case EmulatorProfile::Arm:
      put("\r\nInkArm 1.0 ['$' for help]");
      break;
    case EmulatorProfile::Pump:
      put("\r\nInkPump 1.0 ['$' for help]");
      break;
    case EmulatorProfile::Grbl:
      put("\r\nGrbl 1.1h ['$' for help]");
      break;
  }
  if (alarm_) put("[MSG:'$H'|'$X' to unlock]");
}

int GrblEngine::pump_rate() const {
  if (door_ || sleep_) return 0;  // the door and sleep states stop the spindle
  return static_cast<int>(std::lround(spindle_ * spindle_ovr_ / 100.0));
}

std::string GrblEngine::state() const {
  if (sleep_) return "Sleep";
  if (alarm_) return "Alarm";
  if (door_) return run_ == Run::Cycle ? "Door:2" : "Door:0";
  if (run_ == Run::Hold) return planner_.empty() ? "Hold:0" : "Hold:1";
  if (run_ == Run::Cycle || busy_) return "Run";
  return "Idle";
}

std::string GrblEngine::status() const {
  char b[160];
  const int free_blocks = o_.planner_blocks - 1 - static_cast<int>(planner_.size());
  const int free_rx = o_.rx_buffer - 1 - static_cast<int>(rx_.size());
  if (o_.profile == EmulatorProfile::Pump)
    std::snprintf(b, sizeof b, "<%s|Bf:%d,%d|FS:0,%d>", state().c_str(), free_blocks, free_rx,
                  pump_rate());
  else
    std::snprintf(b, sizeof b, "<%s|MPos:%.3f,%.3f,%.3f|Bf:%d,%d|FS:%.0f,%d|Ov:%d,%d,%d>",
                  state().c_str(), pos_[0], pos_[1], pos_[2], free_blocks, free_rx,
                  run_ == Run::Cycle ? feed_ * feed_ovr_ / 100.0 : 0.0, pump_rate(), feed_ovr_,
                  rapid_ovr_, spindle_ovr_);
  return b;
}

void GrblEngine::realtime(char c, double now) {
  switch (c) {
    case '?':
      put(status());
      break;
    case '!':
      if (run_ == Run::Cycle) run_ = Run::Hold;
      break;
    case '~':
      if (o_.door_switch_open) break;  // GRBL does not resume while the door is open
      door_ = false;                   // door closed and cycle start: spindle back, then motion
      if (run_ == Run::Hold) run_ = planner_.empty() ? Run::Idle : Run::Cycle;
      break;
    case 0x18: {
      ++resets_;
      const bool moving = !planner_.empty() || busy_;
      if (moving) {
        alarm_ = true;
        put("ALARM:3");
      }
      reset(now);
      break;
    }
    default:
      break;
  }
}

void GrblEngine::extended_realtime(unsigned char c) {
  extended_ += static_cast<char>(c);
  auto clamp = [](int v, int lo, int hi) { return std::max(lo, std::min(hi, v)); };
  switch (c) {
    case 0x84:  // CMD_SAFETY_DOOR
      if (!door_ && !alarm_ && !sleep_) {
        door_ = true;
        if (run_ == Run::Cycle) run_ = Run::Hold;
      }
      break;
    case 0x90:
      feed_ovr_ = 100;
      break;  // feed override reset
    case 0x91:
      feed_ovr_ = clamp(feed_ovr_ + 10, 10, 200);
      break;  // coarse +10 %
    case 0x92:
      feed_ovr_ = clamp(feed_ovr_ - 10, 10, 200);
      break;  // coarse -10 %
    case 0x93:
      feed_ovr_ = clamp(feed_ovr_ + 1, 10, 200);
      break;  // fine +1 %
    case 0x94:
      feed_ovr_ = clamp(feed_ovr_ - 1, 10, 200);
      break;  // fine -1 %
    case 0x95:
      rapid_ovr_ = 100;
      break;
    case 0x96:
      rapid_ovr_ = 50;
      break;
    case 0x97:
      rapid_ovr_ = 25;
      break;
    case 0x99:
      spindle_ovr_ = 100;
      break;
    case 0x9A:
      spindle_ovr_ = clamp(spindle_ovr_ + 10, 10, 200);
      break;
    case 0x9B:
      spindle_ovr_ = clamp(spindle_ovr_ - 10, 10, 200);
      break;
    case 0x9C:
      spindle_ovr_ = clamp(spindle_ovr_ + 1, 10, 200);
      break;
    case 0x9D:
      spindle_ovr_ = clamp(spindle_ovr_ - 1, 10, 200);
      break;
    default:
      break;  // 0x85 jog cancel, 0x9E spindle stop (in hold), 0xA0/0xA1 coolant: no effect
  }
}

void GrblEngine::enter_state_fault(const std::string& which) {
  if (which == "door") {
    extended_realtime(0x84);
  } else if (which == "hold") {
    run_ = Run::Hold;  // as if a feed-hold button was pressed
  } else if (which == "sleep") {
    sleep_ = true;  // steppers and spindle off; only a reset wakes it
    planner_.clear();
    run_ = Run::Idle;
    busy_ = false;
    spindle_ = 0;
  }
}

void GrblEngine::receive(const char* data, std::size_t size, double now) {
  advance(now);
  last_rx_ = now;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      // GRBL 1.1h's serial ISR: every byte above 0x7F is a real-time command (or dropped);
      // none reaches the line buffer, wherever it stands in a line.
      extended_realtime(static_cast<unsigned char>(c));
    } else if (c == '?' || c == '!' || c == '~' || c == 0x18) {
      realtime(c, now);
    } else if (static_cast<int>(rx_.size()) < o_.rx_buffer - 1) {
      rx_ += c;
    } else {
      ++overflows_;  // GRBL's serial ISR drops bytes into a full buffer
    }
  }
  process(now);
}

bool GrblEngine::needs_sync(const std::string& line) const { return synchronising_line(line); }

bool synchronising_line(const std::string& line) {
  const std::string s = strip(line);
  if (s.rfind("$H", 0) == 0) return true;
  const Words w = parse_words(s);
  if (w.error) return false;
  return w.has_g(4) || w.has_m(3) || w.has_m(4) || w.has_m(5) || w.has_m(100) || w.has_m(101) ||
         w.has_m(102) || w.has_m(2) || w.has_m(30);
}

void GrblEngine::process(double now) {
  while (!hung_up_ && !busy_ && !sleep_) {
    const auto eol = rx_.find_first_of("\n\r");
    if (eol == std::string::npos) break;
    const std::string line = rx_.substr(0, eol);
    if (needs_sync(line) && !planner_.empty()) break;  // protocol_buffer_synchronize()
    if (static_cast<int>(planner_.size()) >= o_.planner_blocks - 1) break;  // planner full
    rx_.erase(0, eol + 1);
    const std::string r = execute(line, now);
    if (!r.empty()) reply(r, now, true);
  }
}

void GrblEngine::reply(const std::string& text, double now, bool counted) {
  std::string t = text;
  if (counted) {
    ++replies_;
    if (o_.faults.drop_reply == replies_) return;
    if (o_.faults.garble_reply == replies_) t = "o\x7fk~";
  }
  if (o_.faults.reply_delay <= 0 && pending_.empty())
    put(t);  // in order with status reports and alarms, as on GRBL's one TX buffer
  else
    pending_.push_back({now + o_.faults.reply_delay, t});
}

std::string GrblEngine::execute(const std::string& raw, double now) {
  received_.push_back(raw);
  ++lines_;
  const FaultOptions& f = o_.faults;
  if (f.disconnect_after > 0 && lines_ >= f.disconnect_after) {
    hung_up_ = true;
    return "";
  }
  if (f.alarm_on_line == lines_) {
    alarm_ = true;
    planner_.clear();
    run_ = Run::Idle;
    spindle_ = 0;
    put("ALARM:1");
    put("[MSG:Reset to continue]");
    return "error:9";
  }
  if (f.state_on_line == lines_) {
    enter_state_fault(f.state_fault);
    if (sleep_) return "";  // asleep: the line is never answered
  }
  if (f.error_on_line == lines_) return "error:" + std::to_string(f.error_code);
  if (raw.size() > kMaxLine) return "error:11";  // line overflow
  const std::string s = strip(raw);
  if (s.empty()) return "ok";
  if (s[0] == '$') {
    if (s == "$X") {
      if (alarm_) put("[MSG:Caution: Unlocked]");
      alarm_ = false;
      return "ok";
    }
    if (s == "$H") {
      if (o_.profile == EmulatorProfile::Pump) return "error:5";  // homing not enabled
      alarm_ = false;
      pos_[0] = pos_[1] = pos_[2] = 0;
      std::copy(pos_, pos_ + 3, planned_);
      busy_until_ = now + 0.5 * o_.time_scale;
      busy_reply_ = "ok";
      busy_ = true;
      return "";
    }
    if (s == "$SLP") {
      put("ok");
      enter_state_fault("sleep");
      return "";
    }
    if (s == "$$" || s == "$#" || s == "$G" || s == "$I" || s == "$N" || s == "$C") {
      if (s == "$I") put(std::string("[VER:1.1h.emulated:") + to_string(o_.profile) + "]");
      if (s == "$G") put("[GC:G0 G54 G17 G21 G90 G94 M5 M9 T0 F0 S0]");
      return "ok";
    }
    return "error:3";
  }
  if (alarm_) return "error:9";  // G-code locked out during alarm
  const Words w = parse_words(s);
  if (w.error) return "error:" + std::to_string(w.error);
  const EmulatorProfile p = o_.profile;
  for (int l = 0; l < 26; ++l) {
    if (!w.has[l]) continue;
    const char c = static_cast<char>('A' + l);
    const bool ok =
        c == 'N' || (p == EmulatorProfile::Pump ? c == 'S'
                     : p == EmulatorProfile::Arm
                         ? (c == 'X' || c == 'Y' || c == 'Z' || c == 'F' || c == 'P')
                         : (c == 'X' || c == 'Y' || c == 'Z' || c == 'F' || c == 'P' || c == 'S'));
    if (!ok) return "error:20";  // unsupported command / axis word
  }
  for (int g : w.g) {
    const bool ok = p != EmulatorProfile::Pump && (g == 0 || g == 1 || g == 4 || g == 17 ||
                                                   g == 21 || g == 54 || g == 90 || g == 94);
    if (!ok) return "error:20";
  }
  for (int m : w.m) {
    bool ok = m == 2 || m == 30;
    if (p == EmulatorProfile::Pump) ok = ok || m == 3 || m == 5;
    if (p == EmulatorProfile::Grbl) ok = ok || m == 3 || m == 4 || m == 5 || m == 8 || m == 9;
    if (p == EmulatorProfile::Arm) ok = ok || m == 100 || m == 101 || m == 102;
    if (!ok) return "error:20";
  }
  if (w.has['F' - 'A']) feed_ = w.v['F' - 'A'];
  if (w.has_m(3) || w.has_m(4)) {
    const double sv = w.has['S' - 'A'] ? w.v['S' - 'A'] : spindle_;
    if (sv < 0) return "error:4";
    spindle_ = static_cast<int>(std::min(1000.0, std::round(sv)));
  }
  if (w.has_m(5) || w.has_m(2) || w.has_m(30)) spindle_ = 0;
  if (w.has_m(100) || w.has_m(101) || w.has_m(102)) {
    busy_until_ = now + 0.2 * o_.time_scale;  // wrist or fingers move; ok when done
    busy_reply_ = "ok";
    busy_ = true;
    return "";
  }
  if (w.has_g(4)) {
    if (!w.has['P' - 'A'] || w.v['P' - 'A'] < 0) return "error:28";
    busy_until_ = now + w.v['P' - 'A'] * o_.time_scale;
    busy_reply_ = "ok";
    busy_ = true;
    return "";
  }
  if (w.has_g(0)) motion_mode_ = 0;
  if (w.has_g(1)) motion_mode_ = 1;
  if (w.motion_word()) {
    if (motion_mode_ == 1 && feed_ <= 0) return "error:22";  // undefined feed rate
    Block b;
    for (int a = 0; a < 3; ++a)
      b.target[a] = w.has['X' - 'A' + a] ? w.v['X' - 'A' + a] : planned_[a];
    const double d =
        std::sqrt(std::pow(b.target[0] - planned_[0], 2) + std::pow(b.target[1] - planned_[1], 2) +
                  std::pow(b.target[2] - planned_[2], 2));
    const double rate =
        motion_mode_ == 0 ? o_.rapid_rate * rapid_ovr_ / 100.0 : feed_ * feed_ovr_ / 100.0;
    b.duration = d / rate * 60.0 * o_.time_scale;
    std::copy(b.target, b.target + 3, planned_);
    if (planner_.empty()) {
      std::copy(pos_, pos_ + 3, block_from_);
      block_done_ = 0;
    }
    planner_.push_back(b);
    if (run_ == Run::Idle) run_ = door_ ? Run::Hold : Run::Cycle;  // auto cycle start
  }
  return "ok";
}

void GrblEngine::advance(double now) {
  double t = last_advance_;
  if (now < t) now = t;
  for (int guard = 0; guard < 100000; ++guard) {
    bool changed = false;
    if (busy_ && busy_until_ <= now) {
      t = std::max(t, busy_until_);
      busy_ = false;
      reply(busy_reply_, t, true);
      changed = true;
    }
    if (run_ == Run::Cycle && !planner_.empty()) {
      Block& b = planner_.front();
      const double left = b.duration - block_done_;
      if (now - t >= left) {
        t += left;
        std::copy(b.target, b.target + 3, pos_);
        std::copy(pos_, pos_ + 3, block_from_);
        planner_.pop_front();
        block_done_ = 0;
        changed = true;
      } else {
        block_done_ += now - t;
        const double u = b.duration > 0 ? block_done_ / b.duration : 1;
        for (int a = 0; a < 3; ++a) pos_[a] = block_from_[a] + u * (b.target[a] - block_from_[a]);
        t = now;
      }
    }
    if (planner_.empty() && run_ == Run::Cycle) run_ = Run::Idle;
    if (changed) process(t);
    if (!changed) break;
  }
  last_advance_ = now;
  if (o_.profile == EmulatorProfile::Pump && spindle_ > 0 && o_.watchdog > 0 &&
      now - last_rx_ >= o_.watchdog) {
    spindle_ = 0;
    put("[MSG:Pump watchdog: host silent, pump off]");
  }
}

std::string GrblEngine::take_output(double now) {
  advance(now);
  while (!pending_.empty() && pending_.front().release <= now) {
    put(pending_.front().text);
    pending_.pop_front();
  }
  std::string s;
  s.swap(out_);
  return s;
}

double GrblEngine::next_event() const {
  double t = kInf;
  if (!pending_.empty()) t = std::min(t, pending_.front().release);
  if (busy_) t = std::min(t, busy_until_);
  if (run_ == Run::Cycle && !planner_.empty())
    t = std::min(t, last_advance_ + planner_.front().duration - block_done_);
  if (o_.profile == EmulatorProfile::Pump && spindle_ > 0 && o_.watchdog > 0)
    t = std::min(t, last_rx_ + o_.watchdog);
  return t;
}

}  // namespace ink::hw
