#include "hw/program_streamer.h"

#include <algorithm>
#include <cstdio>

#include "core/program/gcode_writer.h"
#include "core/util/log.h"
#include "hw/grbl_engine.h"

namespace ink::hw {

using Clock = std::chrono::steady_clock;
using ms = std::chrono::milliseconds;

namespace {

/// Longest wait for the pump's reply to M5 during an E-STOP (the whole E-STOP must take < 100 ms).
constexpr double kPumpOffWaitMs = 40;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Why a controller state reported while streaming is a fault, or "" for Idle, Run, Jog and
/// Home (the states a stream drives the controller through) and, while the operator holds the
/// feed (`hold_asked`), Hold.
std::string state_fault(const std::string& state, bool hold_asked = false) {
  auto is = [&](const char* s) { return state.rfind(s, 0) == 0; };
  if (state == "Idle" || state == "Run" || state == "Jog" || state == "Home") return "";
  if (hold_asked && is("Hold")) return "";
  if (is("Door"))
    return "safety door open (state " + state +
           "): motion held and spindle off; close it, "
           "check the rig and resume";
  if (is("Hold"))
    return "feed hold this host did not ask for (state " + state +
           "): someone pressed hold or a pause input fired";
  if (is("Alarm")) return "controller in alarm (state Alarm): motion stopped, position may be lost";
  if (is("Sleep")) return "controller asleep (state Sleep): motion and spindle off until a reset";
  if (is("Check")) return "controller in check mode ($C): lines are parsed but not run";
  return "unexpected controller state \"" + state + "\"";
}

}  // namespace

const char* to_string(StreamStatus s) {
  switch (s) {
    case StreamStatus::Done:
      return "done";
    case StreamStatus::Fault:
      return "fault";
    case StreamStatus::Cancelled:
      return "cancelled";
    case StreamStatus::EStopped:
      return "e-stopped";
    case StreamStatus::Refused:
      return "refused";
  }
  return "?";
}

const char* to_string(FaultKind f) {
  switch (f) {
    case FaultKind::None:
      return "none";
    case FaultKind::Timeout:
      return "timeout";
    case FaultKind::Disconnect:
      return "disconnect";
    case FaultKind::Garbled:
      return "garbled reply";
    case FaultKind::DeviceError:
      return "device error";
    case FaultKind::Alarm:
      return "alarm";
    case FaultKind::UnexpectedReset:
      return "unexpected reset";
    case FaultKind::HashMismatch:
      return "hash mismatch";
    case FaultKind::Handshake:
      return "handshake";
    case FaultKind::UnsafeLine:
      return "unsafe line";
    case FaultKind::State:
      return "controller state";
  }
  return "?";
}

ProgramStreamer::ProgramStreamer(QIODevice* arm, QIODevice* pump, StreamerOptions options,
                                 SessionLog* log)
    : arm_(arm, options.arm, log),
      pump_(pump, options.pump, log),
      has_pump_(pump != nullptr),
      o_(std::move(options)),
      log_(log) {}

bool ProgramStreamer::connect(std::string* error) {
  alarmed_.clear();
  if (!arm_.handshake(error)) return false;
  if (has_pump_ && !pump_.handshake(error)) return false;
  std::string names;
  for (GrblChannel* ch : {&arm_, &pump_}) {
    if (ch == &pump_ && !has_pump_) continue;
    const std::string other = ch->state() == "Alarm" ? "" : state_fault(ch->state());
    if (!other.empty()) {  // a door open, asleep...: nothing to unlock, the rig needs a look
      const std::string why = ch->name() + ": " + other;
      if (log_) log_->note("host", "handshake refused: " + why);
      if (error) *error = why;
      return false;
    }
    if (ch->state() != "Alarm") continue;
    alarmed_.push_back(ch);
    names += (names.empty() ? "" : " and ") + ch->name();
  }
  if (alarmed_.empty()) return true;
  if (o_.unlock_alarm) {
    if (log_) log_->note("host", "unlocking " + names + " ($X): the operator confirmed");
    return unlock(error);
  }
  const std::string why =
      names + (alarmed_.size() > 1 ? " are" : " is") +
      " in alarm (GRBL stays locked after a fault, an E-STOP or Ctrl-C during motion, and its "
      "position may be lost): check the rig (re-home it if needed), then clear the alarm with $X "
      "(inkctl send --unlock, or confirm when asked)";
  if (log_) log_->note("host", "handshake refused: " + why);
  if (error) *error = why;
  return false;
}

bool ProgramStreamer::unlock(std::string* error) {
  for (GrblChannel* ch : alarmed_) {
    StreamReport rep;
    if (!roundtrip(*ch, "$X", &rep)) {
      if (error) *error = rep.message;
      return false;
    }
    const std::string st =
        ch->query_state(ch == &arm_ ? o_.arm.banner_timeout_ms : o_.pump.banner_timeout_ms);
    ch->forget();
    if (st.empty() || st == "Alarm") {
      if (error)
        *error = ch->name() + ": still " + (st.empty() ? "silent" : "in alarm") + " after $X";
      return false;
    }
    if (log_) log_->note(ch->name(), "alarm cleared with $X, state " + st);
  }
  alarmed_.clear();
  return true;
}

void ProgramStreamer::request_estop() {
  estop_.store(true);
}

void ProgramStreamer::estop() {
  // Order matters: stop the motion first (feed hold decelerates without losing position), then
  // the ink, then flush both controllers with a soft reset.
  if (arm_.connected()) arm_.send_realtime('!');
  if (has_pump_ && pump_.connected()) {
    // M5 must be executed before the reset flushes the pump's receive buffer: wait (briefly,
    // bounded) for its reply. Lines still outstanding answer first.
    std::size_t replies_due = pump_.outstanding() + 1;
    pump_.send_untracked("M5");
    const auto start = Clock::now();
    while (replies_due > 0 && since(start) * 1000 < kPumpOffWaitMs && pump_.poll(2)) {
      ChannelEvent ev;
      while (replies_due > 0 && pump_.take_event(&ev))
        if (ev.reply.text == "ok" || ev.reply.text.rfind("error:", 0) == 0) --replies_due;
    }
    pump_.send_realtime(0x18);
  }
  if (arm_.connected()) arm_.send_realtime(0x18);
  arm_.forget();
  if (has_pump_) pump_.forget();
  needs_restore_ = true;
  if (log_) {
    log_->note("host", "E-STOP");
    log_->sync();
  }
  log(LogLevel::Warning, "E-STOP sent");
}

bool ProgramStreamer::settle_and_query(std::string* error) {
  bool ok = true;
  for (GrblChannel* ch : {&arm_, &pump_}) {
    if ((ch == &pump_ && !has_pump_) || !ch->connected()) continue;
    std::string err;
    const int timeout = ch == &arm_ ? o_.arm.banner_timeout_ms : o_.pump.banner_timeout_ms;
    if (!ch->settle(&err) || ch->query_state(timeout).empty()) {
      if (ok && error) *error = err.empty() ? ch->name() + ": no status report" : err;
      ok = false;
    }
    ch->forget();
    if (log_)
      log_->note(ch->name(), "after the stop: state " +
                                 (ch->state().empty() ? std::string("unknown") : ch->state()));
  }
  return ok;
}

void ProgramStreamer::safe_stop(const std::string& why) {
  if (log_) log_->note("host", "stopping: " + why);
  estop();
}

bool ProgramStreamer::roundtrip(GrblChannel& ch, const std::string& line, StreamReport* report) {
  ch.send_line(line, -2);
  const auto start = Clock::now();
  while (since(start) * 1000 < o_.ack_timeout_ms) {
    if (estop_.load()) {  // run() turns this into an E-STOP
      report->message = "E-STOP requested";
      return false;
    }
    if (!ch.poll(5)) {
      report->fault = FaultKind::Disconnect;
      report->device = ch.name();
      report->message = ch.name() + ": disconnected";
      return false;
    }
    ChannelEvent ev;
    while (ch.take_event(&ev)) {
      if (ev.reply.kind == GrblReply::Kind::Ok) return true;
      if (ev.reply.kind == GrblReply::Kind::Error || ev.reply.kind == GrblReply::Kind::Garbled) {
        report->fault =
            ev.reply.kind == GrblReply::Kind::Error ? FaultKind::DeviceError : FaultKind::Garbled;
        report->device = ch.name();
        report->message = ch.name() + ": \"" + ev.reply.text + "\" to \"" + line + "\"";
        return false;
      }
    }
  }
  report->fault = FaultKind::Timeout;
  report->device = ch.name();
  report->message = ch.name() + ": no reply to \"" + line + "\"";
  return false;
}

bool ProgramStreamer::restore(const MachineProgram& program, long from, StreamReport* report) {
  // The devices were reset when the fault stopped them: wait for their banners (or reset them
  // again), then unlock and restore the modal state.
  std::string err;
  for (GrblChannel* ch : {&arm_, &pump_}) {
    if (ch == &pump_ && !has_pump_) continue;
    if (!ch->settle(&err)) {
      report->fault = FaultKind::Handshake;
      report->device = ch->name();
      report->message = err;
      return false;
    }
    if (!roundtrip(*ch, "$X", report)) return false;
  }
  if (!roundtrip(arm_, "G21 G90", report)) return false;
  // A reset forgets the modal feed rate; the lines after `from` may rely on it.
  const double feed = program.feed_before(static_cast<std::size_t>(from));
  if (feed > 0) {
    char f[32];
    std::snprintf(f, sizeof f, "F%.0f", feed);
    if (!roundtrip(arm_, f, report)) return false;
  }
  if (has_pump_ && !roundtrip(pump_, "M5", report)) return false;
  needs_restore_ = false;
  return true;
}

void ProgramStreamer::set_operator_hold(bool held) {
  if (held)
    operator_hold_.store(kHeld);
  else {
    int was = kHeld;
    operator_hold_.compare_exchange_strong(was, kResuming);
  }
}

/// One run(): the stream's state and its phases (preflight, restore, feed, status polling,
/// reply handling, timeouts, finish). Lives for one call of run().
class ProgramStreamer::Run {
 public:
  Run(ProgramStreamer& streamer, const MachineProgram& program, long from,
      const CancelToken* cancel, const ProgressFn& progress)
      : s_(streamer),
        program_(program),
        n_(static_cast<long>(program.lines.size())),
        from_(from),
        next_(from),
        cancel_(cancel),
        progress_(progress),
        last_progress_report_(from) {
    rep_.last_acked = from - 1;
    rep_.last_done = from - 1;
    rep_.resume_line = from;
  }

  StreamReport execute(const std::string& approved_hash) {
    s_.operator_hold_.store(kNoHold);  // a hold of an earlier run does not carry over
    if (!preflight(approved_hash)) return rep_;
    if (s_.log_)
      s_.log_->note("host", "run plan " + program_.plan_hash + " program " + program_.hash() +
                                " from line " + std::to_string(from_));
    report_lines();
    const bool resume = from_ > 0 || s_.needs_restore_;
    if (resume && !s_.restore(program_, from_, &rep_)) {
      if (s_.estop_.exchange(false)) {
        s_.estop();
        return finish(StreamStatus::EStopped);
      }
      s_.safe_stop(rep_.message);
      return finish(StreamStatus::Fault);
    }
    // A resume inside a stroke must turn the pump back on before the arm continues the trace.
    restore_rate_ = resume ? program_.pump_rate_before(static_cast<std::size_t>(from_)) : 0;
    for (;;) {
      if (s_.estop_.exchange(false)) {
        s_.estop();
        return finish(StreamStatus::EStopped);
      }
      if (cancel_ && cancel_->cancelled()) {
        rep_.message = "cancelled by the operator";
        s_.safe_stop(rep_.message);
        return finish(StreamStatus::Cancelled);
      }
      if (feed()) break;  // every line acknowledged and the motion complete
      poll_status();
      if (!read() || !check_timeouts()) return rep_;  // fault() has finished the run
      report_lines();
      if (progress_ && rep_.last_acked - last_progress_report_ >= 100) {
        last_progress_report_ = rep_.last_acked;
        progress_(n_ > 0 ? double(rep_.last_acked + 1) / n_ : 1.0,
                  "line " + std::to_string(rep_.last_acked + 1));
      }
    }
    if (progress_) progress_(1.0, "done");
    return finish(StreamStatus::Done);
  }

 private:
  /// Refuses (nothing is sent) a device in alarm, a program not of the approved plan, a line
  /// outside the whitelist or a program for the other rig.
  bool preflight(const std::string& approved_hash) {
    const MachineProgram& p = program_;
    auto refuse = [&](FaultKind k, const std::string& why) {
      rep_.status = StreamStatus::Refused;
      rep_.fault = k;
      rep_.message = why;
      return false;
    };
    if (s_.alarmed())
      return refuse(FaultKind::Alarm,
                    "a device is in alarm: unlock() it first (after the operator confirmed)");
    if (p.plan_hash.empty() || p.plan_hash != approved_hash)
      return refuse(FaultKind::HashMismatch,
                    "the program's plan hash " + p.plan_hash.substr(0, 12) +
                        " is not the approved " + approved_hash.substr(0, 12));
    // Defence in depth: whatever produced the program, nothing outside the whitelist reaches a
    // device (a byte above 0x7F is a real-time command to GRBL, a stray ')' an error).
    for (long i = std::max(0L, from_); i < n_; ++i) {
      const std::string& text = p.lines[static_cast<std::size_t>(i)].text;
      const std::string why = ink::grbl_line_problem(text);
      if (why.empty()) continue;
      refuse(FaultKind::UnsafeLine, "program line " + std::to_string(i) + " \"" +
                                        SessionLog::escape(text) +
                                        "\" must not reach a controller: " + why);
      if (s_.log_) s_.log_->note("host", "refused: " + rep_.message);
      return false;
    }
    if ((p.rig == RigProfile::ArmAndPump) != s_.has_pump_)
      return refuse(FaultKind::None, std::string("a program for the ") + ink::to_string(p.rig) +
                                         " rig needs " +
                                         (s_.has_pump_ ? "no pump port" : "a pump port"));
    return true;
  }

  /// Sends what the rules allow: the arm's lines within its budget, a pump line only at a stroke
  /// boundary (the arm Idle with nothing outstanding), no arm line while the pump switches.
  /// True when everything was sent, acknowledged and the arm reported Idle after it.
  bool feed() {
    GrblChannel& arm = s_.arm_;
    GrblChannel& pump = s_.pump_;
    const bool has_pump = s_.has_pump_;
    while (next_ < n_ || restore_rate_ > 0) {
      if (restore_rate_ > 0) {
        const std::string on = "M3 S" + std::to_string(restore_rate_);
        if (!has_pump) {  // single controller: spindle on in-stream
          if (!arm.can_send(on)) break;
          arm.send_line(on, -2);
          restore_rate_ = 0;
          continue;
        }
        if (arm.outstanding() > 0 || !arm_idle_) {
          need_idle();
          break;
        }
        pump.send_line(on, -2);
        restore_rate_ = 0;
        break;
      }
      const ProgramLine& line = program_.lines[static_cast<std::size_t>(next_)];
      if (has_pump && line.device == Device::Pump) {
        // Stroke boundary: the arm must have reached the start (or finished the trace).
        if (arm.outstanding() > 0 || !arm_idle_) {
          need_idle();
          break;
        }
        if (!pump.can_send(line.text)) break;
        pump.send_line(line.text, next_);
        pump_alive_ = Clock::now();
      } else {
        if (has_pump && pump.outstanding() > 0) break;  // the pump must have switched first
        if (!arm.can_send(line.text)) break;
        if (arm.outstanding() == 0) arm_alive_ = Clock::now();
        arm.send_line(line.text, next_);
        arm_idle_ = false;
        waiting_idle_ = false;
        idle_quiet_ = 0;
      }
      ++next_;
      ++rep_.lines_sent;
    }
    if (next_ >= n_ && restore_rate_ == 0 && arm.outstanding() == 0 &&
        (!has_pump || pump.outstanding() == 0)) {
      if (arm_idle_) return true;
      need_idle();
    }
    return false;
  }

  /// '?' to the arm while waiting for Idle and as a liveness probe while lines are out; to the
  /// pump while it pumps (its watchdog stops the ink after 2 s of silence).
  void poll_status() {
    const StreamerOptions& o = s_.o_;
    if ((waiting_idle_ || s_.arm_.outstanding() > 0) &&
        since(last_poll_) * 1000 >= o.status_poll_ms) {
      s_.arm_.send_realtime('?');
      last_poll_ = Clock::now();
    }
    if (s_.has_pump_ && pump_on_ && since(last_keepalive_) * 1000 >= o.pump_keepalive_ms) {
      s_.pump_.send_realtime('?');
      last_keepalive_ = Clock::now();
    }
  }

  /// Reads both devices (blocking briefly on the one a reply is due from) and handles every
  /// reply. False after a fault.
  bool read() {
    GrblChannel& arm = s_.arm_;
    GrblChannel& pump = s_.pump_;
    const bool pump_first = s_.has_pump_ && pump.outstanding() > 0;
    GrblChannel& wait_on = pump_first ? pump : arm;
    if (!wait_on.poll(5))
      return fault(FaultKind::Disconnect, wait_on.name(), wait_on.name() + ": disconnected");
    if (s_.has_pump_) {
      GrblChannel& other = pump_first ? arm : pump;
      if (!other.poll(0))
        return fault(FaultKind::Disconnect, other.name(), other.name() + ": disconnected");
    }
    for (GrblChannel* ch : {&arm, &pump}) {
      if (ch == &pump && !s_.has_pump_) continue;
      ChannelEvent ev;
      while (ch->take_event(&ev))
        if (!handle(*ch, ev)) return false;
    }
    return true;
  }

  /// One reply. False after a fault.
  bool handle(GrblChannel& ch, const ChannelEvent& ev) {
    const GrblReply& r = ev.reply;
    const bool is_arm = &ch == &s_.arm_;
    switch (r.kind) {
      case GrblReply::Kind::Ok:
        (is_arm ? arm_alive_ : pump_alive_) = Clock::now();
        if (ev.line_id >= 0 && ev.line_id == rep_.last_acked + 1) {
          rep_.last_acked = ev.line_id;
          if (!is_arm || synchronising_line(ev.line_text)) rep_.last_done = ev.line_id;
        }
        if (!is_arm || program_.rig == RigProfile::Grbl) {
          if (ev.line_text.rfind("M3 ", 0) == 0) pump_on_ = true;
          if (ev.line_text == "M5") pump_on_ = false;
        }
        return true;
      case GrblReply::Kind::Error:
        return fault(FaultKind::DeviceError, ch.name(),
                     ch.name() + ": " + r.text + " on line " + std::to_string(ev.line_id) + " \"" +
                         ev.line_text + "\"");
      case GrblReply::Kind::Alarm:
        return fault(FaultKind::Alarm, ch.name(), ch.name() + ": " + r.text);
      case GrblReply::Kind::Garbled:
        return fault(FaultKind::Garbled, ch.name(),
                     ch.name() + ": garbled reply \"" + SessionLog::escape(r.text) + "\"");
      case GrblReply::Kind::Banner:
        if (ev.expected) return true;
        return fault(FaultKind::UnexpectedReset, ch.name(),
                     ch.name() + ": device reset itself (\"" + r.text + "\")");
      case GrblReply::Kind::Status:
        return handle_status(ch, r);
      case GrblReply::Kind::Message:
        if (r.text.find("watchdog") != std::string::npos)  // the ink stopped on its own
          return fault(FaultKind::DeviceError, ch.name(), ch.name() + ": " + r.text);
        return true;
      case GrblReply::Kind::Empty:
        return true;
    }
    return true;
  }

  /// A status report: a state the stream does not drive the controller through is a fault;
  /// the arm's Idle reports tell when the queued motion has run.
  bool handle_status(GrblChannel& ch, const GrblReply& r) {
    std::string why = state_fault(r.state, hold_expected(r.state));
    if (!why.empty() && s_.operator_hold_.load() == kResuming)
      why = "still in feed hold (state " + r.state + ") " + std::to_string(s_.o_.ack_timeout_ms) +
            " ms after Resume: the resume did not reach the controller";
    if (!why.empty()) return fault(FaultKind::State, ch.name(), ch.name() + ": " + why);
    if (&ch != &s_.arm_) return true;
    GrblChannel& arm = s_.arm_;
    if (!r.idle()) arm_alive_ = Clock::now();
    // Idle twice with nothing outstanding (as arm_idle_: a report can slip in between an ok
    // and the cycle start): every acknowledged line has run.
    const bool quiet =
        r.idle() && arm.outstanding() == 0 && (!s_.has_pump_ || s_.pump_.outstanding() == 0);
    idle_quiet_ = quiet ? idle_quiet_ + 1 : 0;
    if (idle_quiet_ >= 2) rep_.last_done = rep_.last_acked;
    if (waiting_idle_ && arm.outstanding() == 0) {
      idle_seen_ = r.idle() ? idle_seen_ + 1 : 0;
      if (idle_seen_ >= 2) {
        arm_idle_ = true;
        waiting_idle_ = false;
      }
    }
    return true;
  }

  /// A device silent with lines outstanding, no status while waiting for Idle, or no Idle in
  /// time is a fault. False after one.
  bool check_timeouts() {
    const StreamerOptions& o = s_.o_;
    GrblChannel& arm = s_.arm_;
    GrblChannel& pump = s_.pump_;
    const std::string silent = ": no reply for " + std::to_string(o.ack_timeout_ms) + " ms";
    if (arm.outstanding() > 0 && since(arm_alive_) * 1000 > o.ack_timeout_ms)
      return fault(FaultKind::Timeout, arm.name(), arm.name() + silent);
    if (s_.has_pump_ && pump.outstanding() > 0 && since(pump_alive_) * 1000 > o.ack_timeout_ms)
      return fault(FaultKind::Timeout, pump.name(), pump.name() + silent);
    if (waiting_idle_ && since(arm.last_rx()) * 1000 > o.ack_timeout_ms)
      return fault(FaultKind::Timeout, arm.name(), arm.name() + ": no status reply");
    if (waiting_idle_ && since(wait_idle_since_) * 1000 > o.idle_timeout_ms)
      return fault(FaultKind::Timeout, arm.name(), arm.name() + ": did not reach Idle");
    return true;
  }

  /// Whether a Hold in this status report is the operator's (Pause, or a Resume the
  /// controller has not acted on yet, for at most the ack timeout).
  bool hold_expected(const std::string& state) {
    int hold = s_.operator_hold_.load();
    if (hold == kResuming && hold_seen_ != kResuming) resuming_since_ = Clock::now();
    hold_seen_ = hold;
    if (hold != kResuming) return hold == kHeld;
    if (state.rfind("Hold", 0) != 0) {
      s_.operator_hold_.compare_exchange_strong(hold, kNoHold);  // resumed
      return false;
    }
    return since(resuming_since_) * 1000 < s_.o_.ack_timeout_ms;
  }

  void need_idle() {
    if (waiting_idle_) return;
    waiting_idle_ = true;
    idle_seen_ = 0;
    wait_idle_since_ = Clock::now();
  }

  /// The line progress callback, when last_acked or last_done moved.
  void report_lines() {
    if (!s_.line_progress_ ||
        (rep_.last_acked == reported_acked_ && rep_.last_done == reported_done_))
      return;
    reported_acked_ = rep_.last_acked;
    reported_done_ = rep_.last_done;
    s_.line_progress_(rep_.last_acked, rep_.last_done);
  }

  /// Records the outcome: the resume line (last_done + 1, or the start of its stroke when the
  /// ink was on there) and the end note.
  StreamReport finish(StreamStatus st) {
    rep_.status = st;
    rep_.seconds = since(t0_);
    if (st == StreamStatus::Done) rep_.last_done = rep_.last_acked;  // ended on Idle
    rep_.resume_line = std::min(rep_.last_done + 1, n_);
    if (rep_.resume_line < n_ &&
        program_.pump_rate_before(static_cast<std::size_t>(rep_.resume_line)) > 0) {
      const int step = program_.lines[static_cast<std::size_t>(rep_.resume_line)].step;
      while (rep_.resume_line > 0 &&
             program_.lines[static_cast<std::size_t>(rep_.resume_line - 1)].step == step)
        --rep_.resume_line;
    }
    report_lines();
    if (s_.log_) {
      s_.log_->note("host", std::string("end: ") + to_string(st) + " " + rep_.message +
                                " last acked " + std::to_string(rep_.last_acked) + " last done " +
                                std::to_string(rep_.last_done) + " resume from " +
                                std::to_string(rep_.resume_line));
      s_.log_->sync();
    }
    return rep_;
  }

  /// Stops the rig (pump off, resets) and finishes with the fault. Returns false.
  bool fault(FaultKind k, const std::string& device, const std::string& message) {
    rep_.fault = k;
    rep_.device = device;
    rep_.message = message;
    s_.safe_stop(message);
    finish(StreamStatus::Fault);
    return false;
  }

  ProgramStreamer& s_;
  const MachineProgram& program_;
  const long n_;
  const long from_;
  long next_;
  const CancelToken* cancel_;
  const ProgressFn& progress_;
  StreamReport rep_;
  const Clock::time_point t0_ = Clock::now();
  int restore_rate_ = 0;   ///< pump rate to switch back on first (a resume inside a stroke)
  bool arm_idle_ = false;  ///< arm confirmed Idle since its last line
  bool waiting_idle_ = false;
  int idle_seen_ = 0;
  int idle_quiet_ = 0;  ///< consecutive Idle reports with nothing outstanding
  bool pump_on_ = false;
  Clock::time_point last_poll_ = Clock::now() - ms(s_.o_.status_poll_ms);
  Clock::time_point last_keepalive_ = Clock::now();
  /// Last ok/error (or non-Idle status) while lines were outstanding.
  Clock::time_point arm_alive_ = Clock::now();
  Clock::time_point pump_alive_ = Clock::now();
  Clock::time_point wait_idle_since_ = Clock::now();
  Clock::time_point resuming_since_ = Clock::now();
  int hold_seen_ = kNoHold;
  long last_progress_report_;
  long reported_acked_ = -2, reported_done_ = -2;
};

StreamReport ProgramStreamer::run(const MachineProgram& program, const std::string& approved_hash,
                                  long from, const CancelToken* cancel,
                                  const ProgressFn& progress) {
  return Run(*this, program, from, cancel, progress).execute(approved_hash);
}

}  // namespace ink::hw
