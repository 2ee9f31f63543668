#pragma once
// Plan -> machine program (G-code per device), following the paper's stroke sequence:
// travel 5 cm above the start, descend, pump on, trace, pump off, lift.
// Arm-bridge dialect (docs/hardware.md): G21 G90, G0/G1 X Y Z F in mm in the workspace frame,
// M100 P<yaw deg> (gripper yaw), M101 (close gripper), M102 (open gripper), $H (home).
// Pump: M3 S<rate 0..1000>, M5.

#include "core/program/drawing_plan.h"
#include "core/program/machine_program.h"

namespace ink {

/// Knobs of the conversion.
struct ProgramOptions {
  RigProfile rig = RigProfile::ArmAndPump;  ///< which devices the lines go to
  bool home_first = false;     ///< emit $H at the start (needs homing on the controller)
  /// Where the fingers close on an object (the simulation's rule, grasp_tip_height(), from the
  /// object's height in the plan's scene; the rig closes once: no retry lower).
  GraspRule grasp;
  double max_pump_s = 1000;    ///< S value of flow 1.0 (GRBL's default $30)
};

/// Longest line (significant characters) GRBL accepts.
constexpr int kMaxLineLength = 79;

/// Why `line` must not be sent to a GRBL 1.1 device, or "" when it may. The whitelist: at most
/// kMaxLineLength characters, each printable ASCII (0x20-0x7E; GRBL 1.1h takes every byte above
/// 0x7F as a real-time command, e.g. 0x84 safety door, 0x91 feed override +10 %), none of the
/// real-time characters `?` `!` `~`, no `;`, and parentheses only as whole, unnested comments
/// (GRBL ends a comment at the first `)`, so `(a(b))` leaves `)` behind: error:1).
std::string grbl_line_problem(const std::string& line);

/// Text from a file (object ids, circuit names) made safe for a G-code comment: every character
/// outside [A-Za-z0-9 _.,:+#=/-] becomes '_' (so "A(1)" -> "A_1_", "\xC3\x91" -> "__").
std::string comment_safe(const std::string& text);

/// Converts a plan. Throws ink::Error ("plan:steps[i]: reason") for a step the rig cannot do
/// (pick/place on a stock GRBL rig, unknown object).
MachineProgram make_program(const DrawingPlan& plan, const ProgramOptions& options = {});

}  // namespace ink
