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

StreamReport ProgramStreamer::run(const MachineProgram& program, const std::string& approved_hash,
                                  long from, const CancelToken* cancel,
                                  const ProgressFn& progress) {
  StreamReport rep;
  operator_hold_.store(kNoHold);  // a hold of an earlier run does not carry over
  const auto t0 = Clock::now();
  rep.last_acked = from - 1;
  rep.last_done = from - 1;
  rep.resume_line = from;
  if (alarmed()) {
    rep.status = StreamStatus::Refused;
    rep.fault = FaultKind::Alarm;
    rep.message = "a device is in alarm: unlock() it first (after the operator confirmed)";
    return rep;
  }
  if (program.plan_hash.empty() || program.plan_hash != approved_hash) {
    rep.status = StreamStatus::Refused;
    rep.fault = FaultKind::HashMismatch;
    rep.message = "the program's plan hash " + program.plan_hash.substr(0, 12) +
                  " is not the approved " + approved_hash.substr(0, 12);
    return rep;
  }
  // Defence in depth: whatever produced the program, nothing outside the whitelist reaches a
  // device (a byte above 0x7F is a real-time command to GRBL, a stray ')' an error).
  for (long i = std::max(0L, from); i < static_cast<long>(program.lines.size()); ++i) {
    const std::string why = ink::grbl_line_problem(program.lines[static_cast<std::size_t>(i)].text);
    if (why.empty()) continue;
    rep.status = StreamStatus::Refused;
    rep.fault = FaultKind::UnsafeLine;
    rep.message = "program line " + std::to_string(i) + " \"" +
                  SessionLog::escape(program.lines[static_cast<std::size_t>(i)].text) +
                  "\" must not reach a controller: " + why;
    if (log_) log_->note("host", "refused: " + rep.message);
    return rep;
  }
  if ((program.rig == RigProfile::ArmAndPump) != has_pump_) {
    rep.status = StreamStatus::Refused;
    rep.message = std::string("a program for the ") + ink::to_string(program.rig) + " rig needs " +
                  (has_pump_ ? "no pump port" : "a pump port");
    return rep;
  }
  if (log_) {
    log_->note("host", "run plan " + program.plan_hash + " program " + program.hash() +
                           " from line " + std::to_string(from));
  }
  const long n = static_cast<long>(program.lines.size());
  auto finish = [&](StreamStatus s) {
    rep.status = s;
    rep.seconds = since(t0);
    if (s == StreamStatus::Done) rep.last_done = rep.last_acked;  // ended on Idle
    rep.resume_line = std::min(rep.last_done + 1, n);
    if (rep.resume_line < n &&
        program.pump_rate_before(static_cast<std::size_t>(rep.resume_line)) > 0) {
      const int step = program.lines[static_cast<std::size_t>(rep.resume_line)].step;
      while (rep.resume_line > 0 &&
             program.lines[static_cast<std::size_t>(rep.resume_line - 1)].step == step)
        --rep.resume_line;
    }
    if (log_) {
      log_->note("host", std::string("end: ") + to_string(s) + " " + rep.message + " last acked " +
                             std::to_string(rep.last_acked) + " last done " +
                             std::to_string(rep.last_done) + " resume from " +
                             std::to_string(rep.resume_line));
      log_->sync();
    }
    return rep;
  };
  auto fault = [&](FaultKind k, const std::string& dev, const std::string& msg) {
    rep.fault = k;
    rep.device = dev;
    rep.message = msg;
    safe_stop(msg);
    return finish(StreamStatus::Fault);
  };
  const bool resume = from > 0 || needs_restore_;
  if (resume && !restore(program, from, &rep)) {
    if (estop_.exchange(false)) {
      estop();
      return finish(StreamStatus::EStopped);
    }
    safe_stop(rep.message);
    return finish(StreamStatus::Fault);
  }
  if (estop_.exchange(false)) {
    estop();
    return finish(StreamStatus::EStopped);
  }

  // A resume inside a stroke must turn the pump back on before the arm continues the trace.
  int restore_rate = resume ? program.pump_rate_before(static_cast<std::size_t>(from)) : 0;
  long next = from;
  bool arm_idle = false;  // arm confirmed Idle since its last line
  int idle_seen = 0;
  int idle_quiet = 0;  // consecutive Idle reports with nothing outstanding
  bool pump_on = false;
  auto last_poll = Clock::now() - ms(o_.status_poll_ms);
  auto last_keepalive = Clock::now();
  auto arm_alive = Clock::now();  // last ok/error or non-Idle status while lines were outstanding
  auto pump_alive = Clock::now();
  auto wait_idle_since = Clock::now();
  bool waiting_idle = false;
  long last_progress_report = from;

  // Whether a Hold in this status report is the operator's (Pause, or a Resume the
  // controller has not acted on yet, for at most the ack timeout).
  auto resuming_since = Clock::now();
  int hold_seen = kNoHold;
  auto hold_expected = [&](const std::string& state) {
    int hold = operator_hold_.load();
    if (hold == kResuming && hold_seen != kResuming) resuming_since = Clock::now();
    hold_seen = hold;
    if (hold != kResuming) return hold == kHeld;
    if (state.rfind("Hold", 0) != 0) {
      operator_hold_.compare_exchange_strong(hold, kNoHold);  // resumed
      return false;
    }
    return since(resuming_since) * 1000 < o_.ack_timeout_ms;
  };

  auto need_idle = [&]() {
    if (!waiting_idle) {
      waiting_idle = true;
      idle_seen = 0;
      wait_idle_since = Clock::now();
    }
  };

  for (;;) {
    if (estop_.exchange(false)) {
      estop();
      return finish(StreamStatus::EStopped);
    }
    if (cancel && cancel->cancelled()) {
      rep.message = "cancelled by the operator";
      safe_stop(rep.message);
      return finish(StreamStatus::Cancelled);
    }

    // Send what the rules allow.
    while (next < n || restore_rate > 0) {
      if (restore_rate > 0 && has_pump_) {
        if (arm_.outstanding() > 0 || !arm_idle) {
          need_idle();
          break;
        }
        pump_.send_line("M3 S" + std::to_string(restore_rate), -2);
        restore_rate = 0;
        break;
      }
      if (restore_rate > 0) {  // single controller: spindle on in-stream
        if (!arm_.can_send("M3 S" + std::to_string(restore_rate))) break;
        arm_.send_line("M3 S" + std::to_string(restore_rate), -2);
        restore_rate = 0;
        continue;
      }
      const ProgramLine& line = program.lines[static_cast<std::size_t>(next)];
      const bool to_pump = has_pump_ && line.device == Device::Pump;
      if (to_pump) {
        // Stroke boundary: the arm must have reached the start (or finished the trace).
        if (arm_.outstanding() > 0 || !arm_idle) {
          need_idle();
          break;
        }
        if (!pump_.can_send(line.text)) break;
        pump_.send_line(line.text, next);
        pump_alive = Clock::now();
      } else {
        if (has_pump_ && pump_.outstanding() > 0) break;  // the pump must have switched first
        if (!arm_.can_send(line.text)) break;
        if (arm_.outstanding() == 0) arm_alive = Clock::now();
        arm_.send_line(line.text, next);
        arm_idle = false;
        waiting_idle = false;
        idle_quiet = 0;
      }
      ++next;
      ++rep.lines_sent;
    }
    if (next >= n && restore_rate == 0 && arm_.outstanding() == 0 &&
        (!has_pump_ || pump_.outstanding() == 0)) {
      if (arm_idle) break;  // everything acknowledged and the motion is complete
      need_idle();
    }

    // Status polling: while waiting for Idle, and as a liveness probe while streaming.
    const bool streaming = arm_.outstanding() > 0;
    if ((waiting_idle || streaming) && since(last_poll) * 1000 >= o_.status_poll_ms) {
      arm_.send_realtime('?');
      last_poll = Clock::now();
    }
    if (has_pump_ && pump_on && since(last_keepalive) * 1000 >= o_.pump_keepalive_ms) {
      pump_.send_realtime('?');
      last_keepalive = Clock::now();
    }

    // Read. Block briefly on the device we expect to hear from.
    const bool pump_first = has_pump_ && pump_.outstanding() > 0;
    GrblChannel& wait_on = pump_first ? pump_ : arm_;
    if (!wait_on.poll(5))
      return fault(FaultKind::Disconnect, wait_on.name(), wait_on.name() + ": disconnected");
    if (has_pump_) {
      GrblChannel& other = pump_first ? arm_ : pump_;
      if (!other.poll(0))
        return fault(FaultKind::Disconnect, other.name(), other.name() + ": disconnected");
    }

    for (GrblChannel* ch : {&arm_, &pump_}) {
      if (ch == &pump_ && !has_pump_) continue;
      ChannelEvent ev;
      while (ch->take_event(&ev)) {
        const GrblReply& r = ev.reply;
        switch (r.kind) {
          case GrblReply::Kind::Ok:
            if (ch == &arm_)
              arm_alive = Clock::now();
            else
              pump_alive = Clock::now();
            if (ev.line_id >= 0 && ev.line_id == rep.last_acked + 1) {
              rep.last_acked = ev.line_id;
              if (ch == &pump_ || synchronising_line(ev.line_text)) rep.last_done = ev.line_id;
            }
            if (ch == &pump_ || program.rig == RigProfile::Grbl) {
              if (ev.line_text.rfind("M3 ", 0) == 0) pump_on = true;
              if (ev.line_text == "M5") pump_on = false;
            }
            break;
          case GrblReply::Kind::Error:
            return fault(FaultKind::DeviceError, ch->name(),
                         ch->name() + ": " + r.text + " on line " + std::to_string(ev.line_id) +
                             " \"" + ev.line_text + "\"");
          case GrblReply::Kind::Alarm:
            return fault(FaultKind::Alarm, ch->name(), ch->name() + ": " + r.text);
          case GrblReply::Kind::Garbled:
            return fault(FaultKind::Garbled, ch->name(),
                         ch->name() + ": garbled reply \"" + SessionLog::escape(r.text) + "\"");
          case GrblReply::Kind::Banner:
            if (ev.expected) break;
            return fault(FaultKind::UnexpectedReset, ch->name(),
                         ch->name() + ": device reset itself (\"" + r.text + "\")");
          case GrblReply::Kind::Status: {
            std::string why = state_fault(r.state, hold_expected(r.state));
            if (!why.empty() && operator_hold_.load() == kResuming)
              why = "still in feed hold (state " + r.state + ") " +
                    std::to_string(o_.ack_timeout_ms) +
                    " ms after Resume: the resume did not reach the controller";
            if (!why.empty()) return fault(FaultKind::State, ch->name(), ch->name() + ": " + why);
            if (ch == &arm_) {
              if (!r.idle()) arm_alive = Clock::now();
              // Idle twice with nothing outstanding (as arm_idle: a report can slip in between
              // an ok and the cycle start): every acknowledged line has run.
              const bool quiet =
                  r.idle() && arm_.outstanding() == 0 && (!has_pump_ || pump_.outstanding() == 0);
              idle_quiet = quiet ? idle_quiet + 1 : 0;
              if (idle_quiet >= 2) rep.last_done = rep.last_acked;
              if (waiting_idle && arm_.outstanding() == 0) {
                idle_seen = r.idle() ? idle_seen + 1 : 0;
                if (idle_seen >= 2) {
                  arm_idle = true;
                  waiting_idle = false;
                }
              }
            }
            break;
          }
          case GrblReply::Kind::Message:
            if (r.text.find("watchdog") != std::string::npos)  // the ink stopped on its own
              return fault(FaultKind::DeviceError, ch->name(), ch->name() + ": " + r.text);
            break;
          case GrblReply::Kind::Empty:
            break;
        }
      }
    }

    if (arm_.outstanding() > 0 && since(arm_alive) * 1000 > o_.ack_timeout_ms)
      return fault(FaultKind::Timeout, arm_.name(),
                   arm_.name() + ": no reply for " + std::to_string(o_.ack_timeout_ms) + " ms");
    if (has_pump_ && pump_.outstanding() > 0 && since(pump_alive) * 1000 > o_.ack_timeout_ms)
      return fault(FaultKind::Timeout, pump_.name(),
                   pump_.name() + ": no reply for " + std::to_string(o_.ack_timeout_ms) + " ms");
    if (waiting_idle && since(arm_.last_rx()) * 1000 > o_.ack_timeout_ms)
      return fault(FaultKind::Timeout, arm_.name(), arm_.name() + ": no status reply");
    if (waiting_idle && since(wait_idle_since) * 1000 > o_.idle_timeout_ms)
      return fault(FaultKind::Timeout, arm_.name(), arm_.name() + ": did not reach Idle");
    if (progress && rep.last_acked - last_progress_report >= 100) {
      last_progress_report = rep.last_acked;
      progress(n > 0 ? double(rep.last_acked + 1) / n : 1.0,
               "line " + std::to_string(rep.last_acked + 1));
    }
  }
  if (progress) progress(1.0, "done");
  return finish(StreamStatus::Done);
}

}  // namespace ink::hw
