#pragma once
// A machine program: the G-code lines of a plan, each tagged with the device it goes to.
// The streamer (hw/) sends them in order; switching from arm lines to pump lines is a
// stroke boundary where the arm must first report Idle (docs/hardware.md).

#include <cstddef>
#include <string>
#include <vector>

namespace ink {

/// Which serial endpoint a line goes to.
enum class Device { Arm, Pump };

/// The rig a program is written for.
enum class RigProfile {
  ArmAndPump,  ///< arm bridge (vendor M-codes) on one port, pump Arduino on another
  Grbl,        ///< one stock GRBL controller: motion plus the pump on the spindle output
};

/// One line (no newline, <= 79 characters) for one device.
struct ProgramLine {
  Device device = Device::Arm;  ///< destination
  std::string text;             ///< the G-code
  int step = -1;                ///< index of the plan step it belongs to, -1 for preamble/postamble
};

/// The program of a plan for one rig.
struct MachineProgram {
  RigProfile rig = RigProfile::ArmAndPump;  ///< the rig it was written for
  std::string plan_hash;                    ///< hash of the plan it was generated from
  std::vector<ProgramLine> lines;           ///< in streaming order

  /// SHA-256 over the device-tagged lines ("A:" or "P:" + text + "\n" each).
  std::string hash() const;
  /// Pump rate (M3 S value) in force just before line `index` (0 when the pump is off).
  int pump_rate_before(std::size_t index) const;
  /// Modal feed rate (last F word of the arm lines, mm/min) in force before line `index`, 0 if
  /// none.
  double feed_before(std::size_t index) const;
  /// The program as text, one "arm| " or "pump| " prefixed line each (for previews).
  std::string listing() const;
};

/// Name of a device ("arm", "pump").
const char* to_string(Device d);
/// Name of a rig profile ("arm+pump", "grbl").
const char* to_string(RigProfile r);

}  // namespace ink
