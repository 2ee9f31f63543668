// inkctl emulate | send: the emulated GRBL devices and headless streaming of an approved plan.
#include <QCoreApplication>
#include <QSerialPort>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include <unistd.h>

#include "app/inkctl/cli_args.h"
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

bool number(const char* s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (!end || *end || end == s || v < 0) return false;
  *out = v;
  return true;
}

bool count(const char* s, long* out) {
  double d = 0;
  if (!number(s, &d) || d != static_cast<long>(d)) return false;
  *out = static_cast<long>(d);
  return true;
}

std::atomic<ink::hw::ProgramStreamer*> g_streamer{nullptr};

void on_interrupt(int) {
  if (auto* s = g_streamer.load()) s->request_estop();  // lock-free atomic store: signal-safe
}

}  // namespace

int cmd_emulate(int argc, char** argv) {
  if (wants_help(argc, argv)) {
    std::printf(
        "usage: inkctl emulate --profile arm|pump|grbl [options]\n"
        "Opens a pseudo-terminal, prints its path on the first line of stdout and plays a GRBL "
        "1.1\n"
        "device on it until interrupted (or --duration seconds).\n"
        "  --time-scale X        real seconds per second of emulated motion (default 1, 0 = "
        "instant)\n"
        "  --drop-reply N        never send the Nth ok/error\n"
        "  --garble-reply N      corrupt the Nth ok/error\n"
        "  --delay S             delay every ok/error by S seconds\n"
        "  --disconnect-after N  hang up after receiving N lines\n"
        "  --error-on-line N     answer line N with error:C (--error-code C, default 20)\n"
        "  --alarm-on-line N     raise ALARM:1 when line N arrives\n"
        "  --state-on-line N     enter a state when line N arrives (--state door|hold|sleep,\n"
        "                        default door: safety door open)\n"
        "  --door-open 1         the safety-door switch is open (state Door from the start)\n"
        "  --boot-delay S        seconds from the port's open to the banner (default 0.05)\n"
        "  --baud B              pace bytes like a UART at B baud (e.g. 115200; default: unpaced)\n"
        "  --watchdog S          pump: stop pumping after S silent seconds (default 2, 0 = off)\n"
        "  --duration S          exit after S seconds\n");
    return kOk;
  }
  ink::hw::EngineOptions o;
  bool have_profile = false;
  double duration = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "inkctl emulate: %s needs a value (or is unknown)\n", a.c_str());
      return kUsage;
    }
    const char* v = argv[++i];
    bool ok = true;
    double d = 0;
    if (a == "--profile") {
      const std::string p = v;
      have_profile = true;
      if (p == "arm")
        o.profile = ink::hw::EmulatorProfile::Arm;
      else if (p == "pump")
        o.profile = ink::hw::EmulatorProfile::Pump;
      else if (p == "grbl")
        o.profile = ink::hw::EmulatorProfile::Grbl;
      else
        ok = false;
    } else if (a == "--time-scale") {
      ok = number(v, &o.time_scale);
    } else if (a == "--drop-reply") {
      ok = count(v, &o.faults.drop_reply);
    } else if (a == "--garble-reply") {
      ok = count(v, &o.faults.garble_reply);
    } else if (a == "--delay") {
      ok = number(v, &o.faults.reply_delay);
    } else if (a == "--disconnect-after") {
      ok = count(v, &o.faults.disconnect_after);
    } else if (a == "--error-on-line") {
      ok = count(v, &o.faults.error_on_line);
    } else if (a == "--error-code") {
      long c = 0;
      ok = count(v, &c);
      o.faults.error_code = static_cast<int>(c);
    } else if (a == "--alarm-on-line") {
      ok = count(v, &o.faults.alarm_on_line);
    } else if (a == "--state-on-line") {
      ok = count(v, &o.faults.state_on_line);
    } else if (a == "--state") {
      o.faults.state_fault = v;
      ok = o.faults.state_fault == "door" || o.faults.state_fault == "hold" ||
           o.faults.state_fault == "sleep";
    } else if (a == "--door-open") {
      o.door_switch_open = std::string(v) == "1";
      ok = o.door_switch_open || std::string(v) == "0";
    } else if (a == "--boot-delay") {
      ok = number(v, &o.boot_delay);
    } else if (a == "--baud") {
      ok = number(v, &o.wire_baud);
    } else if (a == "--watchdog") {
      ok = number(v, &o.watchdog);
    } else if (a == "--duration") {
      ok = number(v, &d);
      duration = d;
    } else {
      std::fprintf(stderr, "inkctl emulate: unknown option %s\n", a.c_str());
      return kUsage;
    }
    if (!ok) {
      std::fprintf(stderr, "inkctl emulate: bad value \"%s\" for %s\n", v, a.c_str());
      return kUsage;
    }
  }
  if (!have_profile) {
    std::fprintf(stderr, "inkctl emulate: --profile arm|pump|grbl is required\n");
    return kUsage;
  }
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
    std::fprintf(stderr,
                 "inkctl emulate: %zu lines received, %ld receive-buffer overflows, state %s\n",
                 st.lines.size(), st.overflows, st.state.c_str());
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "inkctl emulate: %s\n", e.what());
    return kDeviceError;
  }
  return kOk;
}

namespace {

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

}  // namespace

int cmd_send(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(
        argc < 2 ? stderr : stdout,
        "usage: inkctl send --plan P --arm PORT [--pump PORT] [options]\n"
        "Streams an approved plan to the rig. Refuses a plan whose hash differs from the approved\n"
        "one (--approve-hash H, else the plan file's approval.hash). Ctrl-C is an E-STOP.\n"
        "  --rig arm+pump|grbl   two ports (default) or one stock GRBL controller (no --pump)\n"
        "  --mode count|response character counting (default) or send-response for the arm\n"
        "  --from N              resume from program line N (as reported after a fault)\n"
        "  --resume-prompt       after a fault ask on stdin whether to resume at once\n"
        "  --unlock              a controller found in alarm (after a fault, E-STOP or Ctrl-C) is\n"
        "                        cleared with $X without asking (else: asked on a terminal)\n"
        "  --log FILE            session log (default: STATE/sessions/PLAN.session-<UTC>.log,\n"
        "                        STATE = $XDG_STATE_HOME/inkstudio or ~/.local/state/inkstudio)\n"
        "  --ack-timeout MS      fault when a device stays silent this long (default 5000)\n"
        "  --banner-timeout MS   wait for the startup banner (default 2500)\n"
        "  --print               print the program, its hashes and the approval, run send's\n"
        "                        checks and exit (nothing is sent; exit 1 if the plan is invalid)\n"
        "exit: 0 done, 1 refused (unapproved, changed or invalid plan), 2 usage, 3 plan file\n"
        "      unreadable, 4 device error or fault (the resume line is printed)\n");
    return argc < 2 ? kUsage : kOk;
  }
  std::string plan_path, arm_port, pump_port, approve, log_path, rig = "arm+pump", mode = "count";
  long from = 0;
  bool print_only = false;
  bool prompt = false;
  ink::hw::StreamerOptions so;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--print") {
      print_only = true;
      continue;
    }
    if (a == "--resume-prompt") {
      prompt = true;
      continue;
    }
    if (a == "--unlock") {
      so.unlock_alarm = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "inkctl send: %s needs a value (or is unknown)\n", a.c_str());
      return kUsage;
    }
    const char* v = argv[++i];
    long n = 0;
    if (a == "--plan")
      plan_path = v;
    else if (a == "--arm")
      arm_port = v;
    else if (a == "--pump")
      pump_port = v;
    else if (a == "--approve-hash")
      approve = v;
    else if (a == "--log")
      log_path = v;
    else if (a == "--rig")
      rig = v;
    else if (a == "--mode")
      mode = v;
    else if (a == "--from" && count(v, &n))
      from = n;
    else if (a == "--ack-timeout" && count(v, &n))
      so.ack_timeout_ms = static_cast<int>(n);
    else if (a == "--banner-timeout" && count(v, &n))
      so.arm.banner_timeout_ms = so.pump.banner_timeout_ms = static_cast<int>(n);
    else {
      std::fprintf(stderr, "inkctl send: bad option %s %s\n", a.c_str(), v);
      return kUsage;
    }
  }
  if (plan_path.empty() || (!print_only && arm_port.empty()) ||
      (rig != "arm+pump" && rig != "grbl") || (mode != "count" && mode != "response")) {
    std::fprintf(stderr, "inkctl send: need --plan and --arm (see --help)\n");
    return kUsage;
  }
  const bool grbl = rig == "grbl";
  if (!print_only && grbl != pump_port.empty()) {
    std::fprintf(stderr, "inkctl send: --rig %s %s --pump\n", rig.c_str(),
                 grbl ? "takes no" : "needs");
    return kUsage;
  }
  ink::DrawingPlan plan;
  if (!load_plan_reporting(plan_path, &plan)) return kInputError;
  const std::string hash = ink::plan_hash(plan);
  ink::ProgramOptions po;
  po.rig = grbl ? ink::RigProfile::Grbl : ink::RigProfile::ArmAndPump;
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
    try {
      const ink::MachineProgram prog = ink::make_program(plan, po);
      std::printf("; plan %s, program %s, %zu lines\n", hash.c_str(), prog.hash().c_str(),
                  prog.lines.size());
      std::printf("; approval: %s\n", approval.c_str());
      std::fputs(prog.listing().c_str(), stdout);
    } catch (const ink::Error& e) {  // validation has reported it already
      if (issues.empty())
        std::fprintf(stderr, "%s\n", ink::Error::compose(plan_path, e.field(), e.reason()).c_str());
      std::fprintf(stderr, "%s: send would refuse this plan\n", plan_path.c_str());
      return kFailed;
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
  if (from < 0 || from > static_cast<long>(prog.lines.size())) {
    std::fprintf(stderr, "inkctl send: --from %ld is outside the program (0..%zu)\n", from,
                 prog.lines.size());
    return kUsage;
  }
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
  std::fprintf(stderr, "inkctl send: session log %s\n", log_path.c_str());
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
        std::fprintf(stderr, "the ink was on there: the resume traces step %d again from its start\n",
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

int cmd_export(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(
        argc < 2 ? stderr : stdout,
        "usage: inkctl export PLAN.json (--out FILE.nc | --trajectory FILE.csv | both)\n"
        "                     [--rig grbl|arm] [--approve-hash H]\n"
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
        "exit: 0 written, 1 refused, 2 usage, 3 plan file unreadable or cannot write\n");
    return argc < 2 ? kUsage : kOk;
  }
  std::string plan_path, out, rig = "grbl", approve, trajectory;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    const std::size_t eq = a.find('=');
    const std::string key = a.rfind("--", 0) == 0 && eq != std::string::npos ? a.substr(0, eq) : a;
    if (key == "--out" || key == "--rig" || key == "--approve-hash" || key == "--trajectory") {
      if (eq != std::string::npos) {
        v = a.substr(eq + 1);
      } else if (i + 1 < argc) {
        v = argv[++i];
      } else {
        std::fprintf(stderr, "inkctl export: %s needs a value\n", key.c_str());
        return kUsage;
      }
      (key == "--out" ? out : key == "--rig" ? rig : key == "--trajectory" ? trajectory : approve) = v;
    } else if (a.rfind("--", 0) != 0 && plan_path.empty()) {
      plan_path = a;
    } else {
      std::fprintf(stderr, "inkctl export: unexpected argument %s (see --help)\n", a.c_str());
      return kUsage;
    }
  }
  if (plan_path.empty() || (out.empty() && trajectory.empty())) {
    std::fprintf(stderr, "inkctl export: PLAN.json and --out or --trajectory are required\n");
    return kUsage;
  }
  if (rig != "grbl" && rig != "arm") {
    std::fprintf(stderr, "inkctl export: --rig: expected one of grbl, arm\n");
    return kUsage;
  }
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

}  // namespace inkctl
