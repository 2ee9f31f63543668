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
  double grasp_depth = 0.015;  ///< how far below an object's top the fingers close, m
  double max_pump_s = 1000;    ///< S value of flow 1.0 (GRBL's default $30)
};

/// Longest line (significant characters) GRBL accepts.
constexpr int kMaxLineLength = 79;

/// Converts a plan. Throws ink::Error ("plan:steps[i]: reason") for a step the rig cannot do
/// (pick/place on a stock GRBL rig, unknown object).
MachineProgram make_program(const DrawingPlan& plan, const ProgramOptions& options = {});

}  // namespace ink
