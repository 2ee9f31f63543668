// inkctl emulate | send: the emulated GRBL devices and headless streaming of an approved plan.
#include <QCoreApplication>
#include <QSerialPort>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <unistd.h>

#include "app/inkctl/commands.h"
#include "core/program/gcode_writer.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/program/program_export.h"
#include "core/util/atomic_file.h"
#include "core/util/resources.h"
#include "hw/program_streamer.h"
#include "hw/pty_emulator.h"
#include "hw/serial_port.h"

namespace inkctl {

namespace {

std::atomic<ink::hw::ProgramStreamer*> g_streamer{nullptr};

void on_interrupt(int) {
  if (auto* s = g_streamer.load()) s->request_estop();  // lock-free atomic store: signal-safe
}

struct EmulateOptions {
  ink::hw::EngineOptions engine;
  std::string door_open = "0";
  double duration = 0;
};

int emulate(const EmulateOptions& eo) {
  ink::hw::EngineOptions o = eo.engine;
  o.door_switch_open = eo.door_open == "1";
  const double duration = eo.duration;
  // Block the stop signals before the serving thread starts, then wait for one.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    ink::hw::PtyEmulator emu(o);
    std::printf("%s\n", emu.slave_path().c_str());
    std::fflush(stdout);
    if (duration > 0) {
      timespec ts{static_cast<time_t>(duration),
                  static_cast<long>((duration - static_cast<long>(duration)) * 1e9)};
      sigtimedwait(&set, nullptr, &ts);
    } else {
      int sig = 0;
      sigwait(&set, &sig);
    }
    const ink::hw::EmulatorStats st = emu.stats();
    if (!quiet())
      std::fprintf(stderr,
                   "inkctl emulate: %zu lines received, %ld receive-buffer overflows, state %s\n",
                   st.lines.size(), st.overflows, st.state.c_str());
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "inkctl emulate: %s\n", e.what());
    return kDeviceError;
  }
  return kOk;
}

/// Loads a plan file; false after printing its error ("file:field: reason").
bool load_plan_reporting(const std::string& path, ink::DrawingPlan* plan) {
  try {
    *plan = ink::load_plan(path);
    return true;
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
}

struct SendOptions {
  std::string plan_path, arm_port, pump_port, approve, log_path, mode = "count";
  ink::RigProfile rig = ink::RigProfile::ArmAndPump;
  long from = 0;
  bool print_only = false, prompt = false, json = false;
  ink::hw::StreamerOptions streamer;
};

/// send --print --json: the program, its hashes, the approval and send's checks.
template <typename Issues>
nlohmann::ordered_json preview_json(const std::string& plan_path, const std::string& hash,
                                    const std::string& approved, ink::RigProfile rig,
                                    const Issues& issues) {
  const char* approval = approved.empty()   ? "not approved"
                         : approved != hash ? "changed since approval"
                                            : "approved";
  nlohmann::ordered_json j;
  j["plan"] = plan_path;
  j["rig"] = ink::to_string(rig);
  j["plan_hash"] = hash;
  j["approval"] = approval;
  j["approved_hash"] = approved;
  j["issues"] = nlohmann::ordered_json::array();
  for (const auto& i : issues) j["issues"].push_back({{"field", i.field}, {"reason", i.reason}});
  j["sendable"] = issues.empty() && approved == hash;  // what send would do
  return j;
}

int send(const SendOptions& o) {
  const std::string& plan_path = o.plan_path;
  const std::string& arm_port = o.arm_port;
  const std::string& pump_port = o.pump_port;
  const std::string& mode = o.mode;
  const bool print_only = o.print_only, prompt = o.prompt;
  std::string approve = o.approve, log_path = o.log_path;
  long from = o.from;
  ink::hw::StreamerOptions so = o.streamer;
  if (!print_only && arm_port.empty()) usage_error("--arm", "required (or --print)");
  const bool grbl = o.rig == ink::RigProfile::Grbl;
  if (!print_only && grbl != pump_port.empty())
    usage_error("--pump", grbl ? "not used with --rig grbl" : "required with --rig arm+pump");
  ink::DrawingPlan plan;
  if (!load_plan_reporting(plan_path, &plan)) return kInputError;
  const std::string hash = ink::plan_hash(plan);
  ink::ProgramOptions po;
  po.rig = o.rig;
  // The same checks for a preview and for a send: --print says what send would refuse.
  const auto issues = ink::validate_plan(plan, {}, po);
  for (const auto& i : issues)
    std::fprintf(stderr, "%s\n", ink::Error::compose(plan_path, i.field, i.reason).c_str());
  if (print_only) {  // a preview sends nothing
    if (approve.empty()) approve = plan.approval.hash;
    const std::string approval = approve.empty() ? "not approved (send would refuse it)"
                                 : approve != hash
                                     ? "changed since approval (send would refuse it; approved " +
                                           approve.substr(0, 12) + ")"
                                     : "approved";
    nlohmann::ordered_json j = preview_json(plan_path, hash, approve, o.rig, issues);
    ink::MachineProgram prog;
    try {
      prog = ink::make_program(plan, po);
    } catch (const ink::Error& e) {  // validation has reported it already
      if (issues.empty())
        std::fprintf(stderr, "%s\n", ink::Error::compose(plan_path, e.field(), e.reason()).c_str());
      std::fprintf(stderr, "%s: send would refuse this plan\n", plan_path.c_str());
      if (o.json) {
        if (issues.empty()) j["issues"].push_back({{"field", e.field()}, {"reason", e.reason()}});
        j["sendable"] = false;
        std::cout << j.dump(2) << "\n";
      }
      return kFailed;
    }
    if (o.json) {
      j["program_hash"] = prog.hash();
      j["lines"] = nlohmann::ordered_json::array();
      for (const ink::ProgramLine& l : prog.lines)
        j["lines"].push_back(
            {{"device", ink::to_string(l.device)}, {"step", l.step}, {"text", l.text}});
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("; plan %s, program %s, %zu lines\n", hash.c_str(), prog.hash().c_str(),
                  prog.lines.size());
      std::printf("; approval: %s\n", approval.c_str());
      std::fputs(prog.listing().c_str(), stdout);
    }
    if (!issues.empty()) {
      // Past kMaxPlanIssues the list ends with one line counting the rest.
      const std::string what =
          issues.size() > ink::kMaxPlanIssues
              ? "the first " + std::to_string(ink::kMaxPlanIssues) +
                    " problems and the count of the rest"
              : std::to_string(issues.size()) + (issues.size() > 1 ? " problems" : " problem");
      std::fprintf(stderr, "%s: send would refuse this plan (%s above)\n", plan_path.c_str(),
                   what.c_str());
      return kFailed;
    }
    return kOk;
  }
  // The one send gate (approval, validation) that export and the app use too.
  const ink::SendGate gate = ink::sendable(plan, po, approve);
  if (!gate.ok()) {
    if (gate.status != ink::SendGate::Status::Invalid)  // the issues are printed above
      std::fprintf(stderr, "%s: %s\n", plan_path.c_str(), gate.message.c_str());
    return kFailed;
  }
  const ink::MachineProgram prog = ink::make_program(plan, po);
  if (from > static_cast<long>(prog.lines.size()))
    usage_error("--from", "outside the program (0.." + std::to_string(prog.lines.size()) +
                              "): " + std::to_string(from));
  int qargc = 1;
  char qname[] = "inkctl";
  char* qargv[] = {qname, nullptr};
  QCoreApplication app(qargc, qargv);
  if (log_path.empty()) {
    char stamp[32];
    const std::time_t t = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&t));
    std::error_code ec;
    std::filesystem::create_directories(ink::session_log_dir(), ec);
    log_path = ink::session_log_dir() + "/" + std::filesystem::path(plan_path).stem().string() +
               ".session-" + stamp + ".log";
  }
  if (!quiet()) std::fprintf(stderr, "inkctl send: session log %s\n", log_path.c_str());
  std::string err;
  auto arm = ink::hw::open_serial(arm_port, 115200, &err);
  std::unique_ptr<QSerialPort> pump;
  if (arm && !grbl) pump = ink::hw::open_serial(pump_port, 115200, &err);
  if (!arm || (!grbl && !pump)) {
    std::fprintf(stderr, "inkctl send: %s\n", err.c_str());
    return kDeviceError;
  }
  so.arm.mode =
      mode == "count" ? ink::hw::StreamMode::CharacterCounting : ink::hw::StreamMode::SendResponse;
  // The arm needs the bridge's vendor codes (M100-M102); the pump's M3 S / M5 / $X are plain
  // GRBL, so a stock GRBL board is a pump too (docs/hardware.md, "Device profiles").
  so.arm.banner_prefix = grbl ? ink::hw::kGrblBanners : ink::hw::kArmBanners;
  so.pump.banner_prefix = ink::hw::kPumpBanners;
  try {
    ink::hw::SessionLog log(log_path);
    ink::hw::ProgramStreamer streamer(arm.get(), pump.get(), so, &log);
    if (!streamer.connect(&err)) {
      std::fprintf(stderr, "inkctl send: %s\n", err.c_str());
      if (!grbl && err.find("\"Grbl") != std::string::npos && err.rfind("arm:", 0) == 0)
        std::fprintf(stderr,
                     "inkctl send: a stock GRBL board has no gripper or yaw codes; for a plan "
                     "of strokes only use --rig grbl (no --pump)\n");
      if (!streamer.alarmed()) return kDeviceError;
      // The operator confirms on a terminal (or with --resume-prompt on stdin); else exit with
      // the exact advice.
      if (!(prompt || isatty(STDIN_FILENO))) {
        std::fprintf(stderr, "inkctl send: nothing sent. Run again with --unlock to clear it.\n");
        return kDeviceError;
      }
      std::fprintf(stderr, "clear the alarm with $X now? [y/N] ");
      char answer[16] = {0};
      if (!std::fgets(answer, sizeof answer, stdin) || (answer[0] != 'y' && answer[0] != 'Y')) {
        std::fprintf(stderr, "inkctl send: nothing sent. Run again with --unlock to clear it.\n");
        return kDeviceError;
      }
      log.note("host", "the operator confirmed the unlock");
      if (!streamer.unlock(&err)) {
        std::fprintf(stderr, "inkctl send: %s\n", err.c_str());
        return kDeviceError;
      }
    }
    if (from > 0) {
      // GRBL without homing trusts its position; a board that resets when the port opens
      // comes up at 0 without an alarm, which no handshake can tell from a real zero.
      const char* warn =
          "resuming: the arm must stand where the program left it. A board that resets when "
          "its port opens (an Arduino Uno) forgets its position and raises no alarm: home it "
          "or put the arm back at its zero first (docs/hardware.md)";
      std::fprintf(stderr, "inkctl send: %s\n", warn);
      log.note("host", warn);
    }
    g_streamer = &streamer;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    for (;;) {
      const ink::hw::StreamReport r = streamer.run(prog, gate.approved, from);
      std::fprintf(stderr, "inkctl send: %s after %ld lines in %.2f s; session log %s\n",
                   ink::hw::to_string(r.status), r.lines_sent, r.seconds, log_path.c_str());
      if (r.status == ink::hw::StreamStatus::Done) return kOk;
      if (r.status == ink::hw::StreamStatus::Refused) {
        std::fprintf(stderr, "inkctl send: refused: %s\n", r.message.c_str());
        return kFailed;
      }
      if (r.status == ink::hw::StreamStatus::Fault)
        std::fprintf(stderr, "inkctl send: %s: %s\n", ink::hw::to_string(r.fault),
                     r.message.c_str());
      const long last = r.last_acked;
      std::fprintf(stderr, "last acknowledged line: %ld%s%s%s\n", last, last >= 0 ? " \"" : "",
                   last >= 0 ? prog.lines[static_cast<std::size_t>(last)].text.c_str() : "",
                   last >= 0 ? "\"" : "");
      if (r.last_done >= 0)
        std::fprintf(stderr, "last line known executed: %ld (an ok means queued, not done)\n",
                     r.last_done);
      else
        std::fprintf(stderr, "no line is known to have been executed (an ok means queued)\n");
      if (r.resume_from() <= r.last_done)
        std::fprintf(stderr,
                     "the ink was on there: the resume traces step %d again from its start\n",
                     prog.lines[static_cast<std::size_t>(r.resume_from())].step);
      std::fprintf(stderr,
                   "pump forced off. After checking the rig, resume with: --from %ld --unlock\n"
                   "(--unlock clears with $X the alarm a reset during motion leaves)\n",
                   r.resume_from());
      if (!prompt || r.status == ink::hw::StreamStatus::EStopped) return kDeviceError;
      // The operator confirms on stdin; anything but "y" ends the session.
      std::fprintf(stderr, "resume from line %ld now? [y/N] ", r.resume_from());
      char answer[16] = {0};
      if (!std::fgets(answer, sizeof answer, stdin) || (answer[0] != 'y' && answer[0] != 'Y'))
        return kDeviceError;
      from = r.resume_from();
    }
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  }
}

struct ExportOptions {
  std::string plan_path, out, rig = "grbl", approve, trajectory;
};

int export_plan(const ExportOptions& o) {
  const std::string &plan_path = o.plan_path, &out = o.out, &rig = o.rig, &approve = o.approve,
                    &trajectory = o.trajectory;
  if (out.empty() && trajectory.empty()) usage_error("--out or --trajectory", "one is required");
  ink::DrawingPlan plan;
  if (!load_plan_reporting(plan_path, &plan)) return kInputError;
  ink::ProgramOptions po;
  po.rig = rig == "grbl" ? ink::RigProfile::Grbl : ink::RigProfile::ArmAndPump;
  const ink::SendGate gate = ink::sendable(plan, po, approve);
  if (!gate.ok()) {
    for (const auto& is : gate.issues)
      std::fprintf(stderr, "%s\n", ink::Error::compose(plan_path, is.field, is.reason).c_str());
    std::fprintf(stderr, "%s: %s\n", plan_path.c_str(), gate.message.c_str());
    return kFailed;
  }
  try {
    if (!trajectory.empty()) {
      const std::string csv = ink::trajectory_csv(ink::make_program(plan, po));
      ink::write_file_atomic(trajectory, csv);
      std::size_t rows = 0;
      for (char c : csv) rows += c == '\n';
      std::printf("%s: %zu timed tool poses\n", trajectory.c_str(), rows - 1);
    }
    if (out.empty()) return kOk;
    for (const ink::ExportedFile& f : ink::export_program(plan, po, approve)) {
      const std::string path = ink::exported_file_path(out, f);
      ink::write_file_atomic(path, f.text);
      std::size_t lines = 0;
      for (char c : f.text) lines += c == '\n';
      std::printf("%s: %zu lines (%s)\n", path.c_str(), lines,
                  rig == "grbl" ? "stock GRBL" : ink::to_string(f.device));
    }
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", ink::Error::compose(plan_path, e.field(), e.reason()).c_str());
    return e.field() == "approval" ? kFailed : kInputError;
  }
  return kOk;
}

}  // namespace

Command add_emulate(CLI::App& app) {
  auto o = std::make_shared<EmulateOptions>();
  CLI::App* c = add_command(
      app, "emulate", "play a GRBL device (arm, pump, grbl) on a pseudo-terminal",
      "Opens a pseudo-terminal, prints its path on the first line of stdout and plays a GRBL\n"
      "1.1 device on it until interrupted (or --duration seconds).\n"
      "exit: 0 stopped (a signal or --duration), 2 usage, 4 no pseudo-terminal");
  ink::hw::EngineOptions& e = o->engine;
  ink::hw::FaultOptions& f = e.faults;
  add_enum(c, "--profile", &e.profile,
           {ink::hw::EmulatorProfile::Arm, ink::hw::EmulatorProfile::Pump,
            ink::hw::EmulatorProfile::Grbl},
           "the device played")
      ->required();
  const CLI::Validator seconds = real("a number >= 0", [](double v) { return v >= 0; });
  c->add_option("--time-scale", e.time_scale,
                "real seconds per second of emulated motion (default 1, 0 = instant)")
      ->type_name("X")
      ->check(seconds);
  c->add_option("--drop-reply", f.drop_reply, "never send the Nth ok/error")
      ->type_name("N")
      ->check(whole());
  c->add_option("--garble-reply", f.garble_reply, "corrupt the Nth ok/error")
      ->type_name("N")
      ->check(whole());
  c->add_option("--delay", f.reply_delay, "delay every ok/error by S seconds")
      ->type_name("S")
      ->check(seconds);
  c->add_option("--disconnect-after", f.disconnect_after, "hang up after receiving N lines")
      ->type_name("N")
      ->check(whole());
  c->add_option("--error-on-line", f.error_on_line,
                "answer line N with error:C (--error-code C, default 20)")
      ->type_name("N")
      ->check(whole());
  c->add_option("--error-code", f.error_code, "the code of --error-on-line (default 20)")
      ->type_name("C")
      ->check(whole(0, std::numeric_limits<int>::max()));
  c->add_option("--alarm-on-line", f.alarm_on_line, "raise ALARM:1 when line N arrives")
      ->type_name("N")
      ->check(whole());
  c->add_option("--state-on-line", f.state_on_line, "enter --state when line N arrives")
      ->type_name("N")
      ->check(whole());
  c->add_option("--state", f.state_fault,
                "the state --state-on-line enters: door (default: safety door open), hold or "
                "sleep")
      ->check(one_of({"door", "hold", "sleep"}));
  c->add_option("--door-open", o->door_open,
                "1: the safety-door switch is open (state Door from the start)")
      ->check(one_of({"0", "1"}));
  c->add_option("--boot-delay", e.boot_delay,
                "seconds from the port's open to the banner (default 0.05)")
      ->type_name("S")
      ->check(seconds);
  c->add_option("--baud", e.wire_baud,
                "pace bytes like a UART at B baud (e.g. 115200; default: unpaced)")
      ->type_name("B")
      ->check(seconds);
  c->add_option("--watchdog", e.watchdog,
                "pump: stop pumping after S silent seconds (default 2, 0 = off)")
      ->type_name("S")
      ->check(seconds);
  c->add_option("--duration", o->duration, "exit after S seconds")->type_name("S")->check(seconds);
  return {c, [o] { return emulate(*o); }};
}

Command add_send(CLI::App& app) {
  auto o = std::make_shared<SendOptions>();
  CLI::App* c = add_command(
      app, "send", "stream an approved plan to the arm and the pump",
      "Streams an approved plan to the rig. Refuses a plan whose hash differs from the approved\n"
      "one (--approve-hash H, else the plan file's approval.hash). Ctrl-C is an E-STOP.\n"
      "--print --json: one JSON document on stdout: plan, rig, plan_hash, approval\n"
      "(approved, not approved, changed since approval), approved_hash, issues [{field,\n"
      "reason}], sendable, program_hash and lines [{device, step, text}].\n"
      "exit: 0 done, 1 refused (unapproved, changed or invalid plan), 2 usage, 3 plan file\n"
      "      unreadable, 4 device error or fault (the resume line is printed)");
  c->add_option("--plan", o->plan_path, "the plan file")->type_name("P")->required();
  c->add_option("--arm", o->arm_port, "the arm's serial port (or the GRBL board's)")
      ->type_name("PORT");
  c->add_option("--pump", o->pump_port, "the pump's serial port (not with --rig grbl)")
      ->type_name("PORT");
  c->add_option("--approve-hash", o->approve, "the approved plan hash")->type_name("H");
  add_enum(c, "--rig", &o->rig, {ink::RigProfile::ArmAndPump, ink::RigProfile::Grbl},
           "two ports (default arm+pump) or one stock GRBL controller (grbl, no --pump)");
  c->add_option("--mode", o->mode,
                "character counting (count, default) or send-response (response) for the arm")
      ->check(one_of({"count", "response"}));
  c->add_option("--from", o->from, "resume from program line N (as reported after a fault)")
      ->type_name("N")
      ->check(whole(0, std::numeric_limits<long>::max()));
  c->add_flag("--resume-prompt", o->prompt, "after a fault ask on stdin whether to resume at once");
  c->add_flag("--unlock", o->streamer.unlock_alarm,
              "a controller found in alarm (after a fault, E-STOP or Ctrl-C) is cleared with $X "
              "without asking (else: asked on a terminal)");
  c->add_option("--log", o->log_path,
                "session log (default: STATE/sessions/PLAN.session-<UTC>.log, STATE = "
                "$XDG_STATE_HOME/inkstudio or ~/.local/state/inkstudio)")
      ->type_name("FILE");
  const CLI::Validator ms = whole(0, std::numeric_limits<int>::max());
  c->add_option("--ack-timeout", o->streamer.ack_timeout_ms,
                "fault when a device stays silent this long (default 5000)")
      ->type_name("MS")
      ->check(ms);
  c->add_option_function<int>(
       "--banner-timeout",
       [o](const int& v) {
         o->streamer.arm.banner_timeout_ms = o->streamer.pump.banner_timeout_ms = v;
       },
       "MS: wait for the startup banner (default 2500)")
      ->check(ms);
  CLI::Option* print = c->add_flag(
      "--print", o->print_only,
      "print the program, its hashes and the approval, run send's checks and exit (nothing is "
      "sent; exit 1 if the plan is invalid)");
  c->add_flag("--json", o->json, "with --print: machine-readable result on stdout")->needs(print);
  return {c, [o] { return send(*o); }};
}

Command add_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* c = add_command(
      app, "export", "an approved plan's program as G-code files for other senders",
      "Writes an approved plan's program as G-code for another sender. --rig grbl (default):\n"
      "one stock-GRBL program, the pump on the spindle (M3 S / M5); only a drawing-only plan\n"
      "(stock GRBL has no gripper). --rig arm: the arm and the pump programs of any plan in\n"
      "the bridge dialect, as FILE.arm.nc and FILE.pump.nc. Each file starts with ( )\n"
      "comments naming InkStudio's version, the plan and program hashes and the approval;\n"
      "every line is one GRBL 1.1 accepts. Refuses an unapproved, changed or invalid plan\n"
      "like send. InkStudio's own sender adds what a stock sender lacks: resume from the\n"
      "last executed line, the pump interlock and E-STOP (docs/hardware.md).\n"
      "--trajectory: the tool's timed path as CSV for a MoveIt or vendor script, columns\n"
      "t_s,step,line,x_m,y_m,z_m,yaw_rad,gripper,pump (world frame, metres, radians;\n"
      "gripper 1 = closed, pump 1 = on; straight lines between rows).\n"
      "exit: 0 written, 1 refused, 2 usage, 3 plan file unreadable or cannot write");
  c->add_option("PLAN", o->plan_path, "the approved plan file")->required();
  c->add_option("--out", o->out, "the G-code file (--rig arm: FILE.arm.nc, FILE.pump.nc)")
      ->type_name("FILE.nc");
  c->add_option("--trajectory", o->trajectory, "the timed tool poses")->type_name("FILE.csv");
  c->add_option("--rig", o->rig, "grbl (default) or arm")->check(one_of({"grbl", "arm"}));
  c->add_option("--approve-hash", o->approve, "the approved plan hash")->type_name("H");
  return {c, [o] { return export_plan(*o); }};
}

}  // namespace inkctl
