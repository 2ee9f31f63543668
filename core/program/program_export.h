#pragma once
// The one send gate (approval, validation, program) used by `inkctl send`, `inkctl export` and
// the app, and the export of an approved plan's program as G-code files for the senders
// people already use (docs/hardware.md "Exporting G-code").

#include <string>
#include <vector>

#include "core/program/drawing_plan.h"
#include "core/program/gcode_writer.h"
#include "core/program/machine_program.h"
#include "core/program/plan_validation.h"

namespace ink {

/// Whether a plan may go to a rig, and why not.
struct SendGate {
  enum class Status { Ok, NotApproved, Changed, Invalid };
  Status status = Status::Ok;
  std::string hash;               ///< plan_hash() of the plan now
  std::string approved;           ///< the approval hash it was checked against
  std::vector<PlanIssue> issues;  ///< validate_plan()'s findings (Invalid when any)
  std::string message;            ///< one line for the operator (empty when Ok)
  bool ok() const { return status == Status::Ok; }
};

/// Checks a plan for `options.rig`: approved (`approve_hash`, else the plan's own
/// approval.hash) with the hash of the plan as it is now, and valid (validate_plan()).
SendGate sendable(const DrawingPlan& plan, const ProgramOptions& options,
                  const std::string& approve_hash = "");

/// One exported file: its suffix ("" for the single file of a stock GRBL rig, ".arm" /
/// ".pump" for the two of the arm rig), the device it is for and its text (lines ending in
/// "\n").
struct ExportedFile {
  std::string suffix;
  Device device = Device::Arm;
  std::string text;
};

/// The program of an approved plan as G-code files: a stock GRBL rig gets one file (motion and
/// the pump as its spindle, M3/M5), the arm rig two in the bridge dialect (arm, pump). Each
/// starts with `( )` comments naming InkStudio's version, the plan and program hashes and the
/// approval; every line passes grbl_line_problem() (nothing GRBL 1.1 rejects, no byte above
/// 0x7F). Throws ink::Error(field "approval" or the first issue's field) for a plan that
/// sendable() refuses.
std::vector<ExportedFile> export_program(const DrawingPlan& plan, const ProgramOptions& options,
                                         const std::string& approve_hash = "");

/// Where an exported file goes for the --out path `out`: `out` itself for the single file of a
/// stock GRBL rig, else the suffix before the extension ("rig.nc" -> "rig.arm.nc").
std::string exported_file_path(const std::string& out, const ExportedFile& file);

/// Writes export_program()'s files for `out` (atomically); returns their paths.
std::vector<std::string> write_exported_program(const DrawingPlan& plan,
                                                const ProgramOptions& options,
                                                const std::string& out,
                                                const std::string& approve_hash = "");

/// The tool's timed path through a program as CSV for a MoveIt or vendor script: header
/// `t_s,step,line,x_m,y_m,z_m,yaw_rad,gripper,pump` (kTrajectoryHeader), one row per
/// plan_motion() key: seconds from the start (estimate_duration's model), the plan step (-1
/// preamble), the program line that leads there, the tool point in the world frame (metres),
/// the gripper yaw, gripper 1 = closed, pump 1 = on. The tool moves in straight lines between
/// rows.
std::string trajectory_csv(const MachineProgram& program);
constexpr char kTrajectoryHeader[] = "t_s,step,line,x_m,y_m,z_m,yaw_rad,gripper,pump";

}  // namespace ink
