#include "core/program/program_export.h"

#include <cstdio>
#include <filesystem>

#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/version.h"

namespace ink {

SendGate sendable(const DrawingPlan& plan, const ProgramOptions& options,
                  const std::string& approve_hash) {
  SendGate g;
  g.hash = plan_hash(plan);
  g.approved = approve_hash.empty() ? plan.approval.hash : approve_hash;
  g.issues = validate_plan(plan, {}, options);
  if (g.approved.empty()) {
    g.status = SendGate::Status::NotApproved;
    g.message = "refusing: the plan is not approved (hash " + g.hash + ")";
  } else if (g.approved != g.hash) {
    g.status = SendGate::Status::Changed;
    g.message = "refusing: the plan changed since approval (approved " + g.approved + ", now " +
                g.hash + ")";
  } else if (!g.issues.empty()) {
    g.status = SendGate::Status::Invalid;
    g.message = "refusing: the plan is invalid (" + std::to_string(g.issues.size()) +
                (g.issues.size() > 1 ? " problems)" : " problem)");
  }
  return g;
}

namespace {

/// `( text )` cut to GRBL's line length.
std::string comment(const std::string& text) {
  std::string t = comment_safe(text);
  if (t.size() > static_cast<std::size_t>(kMaxLineLength) - 2) t.resize(kMaxLineLength - 2);
  return "(" + t + ")";
}

}  // namespace

std::vector<ExportedFile> export_program(const DrawingPlan& plan, const ProgramOptions& options,
                                         const std::string& approve_hash) {
  const SendGate g = sendable(plan, options, approve_hash);
  if (!g.ok()) {
    if (g.status == SendGate::Status::Invalid)
      throw Error("plan", g.issues.front().field, g.issues.front().reason);
    throw Error("plan", "approval", g.message);
  }
  const MachineProgram prog = make_program(plan, options);
  std::vector<ExportedFile> files;
  if (options.rig == RigProfile::Grbl) {
    files.push_back({"", Device::Arm, ""});
  } else {
    files.push_back({".arm", Device::Arm, ""});
    files.push_back({".pump", Device::Pump, ""});
  }
  for (ExportedFile& f : files) {
    const std::vector<std::string> head = {
        "InkStudio " + std::string(version()) + " commit " + commit(),
        std::string("rig ") + to_string(options.rig) +
            (options.rig == RigProfile::Grbl ? "" : std::string(", ") + to_string(f.device) +
                                                        " program"),
        "plan " + g.hash,
        "program " + prog.hash(),
        "approved by " + plan.approval.by + " at " + plan.approval.at};
    for (const std::string& h : head) f.text += comment(h) + "\n";
  }
  for (const ProgramLine& l : prog.lines) {
    ExportedFile& f = options.rig == RigProfile::Grbl ? files[0]
                      : l.device == Device::Arm      ? files[0]
                                                     : files[1];
    f.text += l.text + "\n";
  }
  for (const ExportedFile& f : files) {
    std::size_t at = 0, n = 0;
    while (at < f.text.size()) {
      const std::size_t e = f.text.find('\n', at);
      const std::string line = f.text.substr(at, e - at);
      const std::string bad = grbl_line_problem(line);
      if (!bad.empty())  // cannot happen: make_program and comment() keep to the whitelist
        throw Error("export", "line " + std::to_string(n + 1), bad + ": " + line);
      at = e + 1, ++n;
    }
  }
  return files;
}

std::string exported_file_path(const std::string& out, const ExportedFile& f) {
  if (f.suffix.empty()) return out;
  const std::filesystem::path o(out);
  return (o.parent_path() / (o.stem().string() + f.suffix + o.extension().string())).string();
}

std::vector<std::string> write_exported_program(const DrawingPlan& plan,
                                                const ProgramOptions& options,
                                                const std::string& out,
                                                const std::string& approve_hash) {
  std::vector<std::string> paths;
  for (const ExportedFile& f : export_program(plan, options, approve_hash)) {
    paths.push_back(exported_file_path(out, f));
    write_file_atomic(paths.back(), f.text);
  }
  return paths;
}

std::string trajectory_csv(const MachineProgram& program) {
  std::string out = std::string(kTrajectoryHeader) + "\n";
  char row[200];
  for (const MotionKey& k : plan_motion(program)) {
    std::snprintf(row, sizeof row, "%.3f,%d,%ld,%.5f,%.5f,%.5f,%.5f,%d,%d\n", k.t, k.step, k.line,
                  k.tool.x, k.tool.y, k.tool.z, k.yaw, k.closed ? 1 : 0, k.pumping ? 1 : 0);
    out += row;
  }
  return out;
}

}  // namespace ink
