#include "core/program/machine_program.h"

#include <cstdlib>

#include "core/program/sha256.h"

namespace ink {

std::string MachineProgram::hash() const {
  Sha256 h;
  for (const ProgramLine& l : lines) {
    h.update(l.device == Device::Arm ? "A:" : "P:");
    h.update(l.text);
    h.update("\n");
  }
  return h.hex_digest();
}

int MachineProgram::pump_rate_before(std::size_t index) const {
  int rate = 0;
  for (std::size_t i = 0; i < index && i < lines.size(); ++i) {
    const std::string& t = lines[i].text;
    if (t == "M5" || t.rfind("M5 ", 0) == 0) rate = 0;
    if (t.rfind("M3 ", 0) == 0) {
      const auto s = t.find('S');
      rate = s == std::string::npos ? 0 : std::atoi(t.c_str() + s + 1);
    }
  }
  return rate;
}

double MachineProgram::feed_before(std::size_t index) const {
  double f = 0;
  for (std::size_t i = 0; i < index && i < lines.size(); ++i) {
    if (lines[i].device != Device::Arm) continue;
    const std::string& t = lines[i].text;
    if (t.empty() || t[0] == '(' || t[0] == '$') continue;
    const auto p = t.find('F');
    if (p != std::string::npos) f = std::atof(t.c_str() + p + 1);
  }
  return f;
}

std::string MachineProgram::listing() const {
  std::string s;
  for (const ProgramLine& l : lines)
    s += std::string(l.device == Device::Arm ? "arm | " : "pump| ") + l.text + "\n";
  return s;
}

const char* to_string(Device d) {
  return d == Device::Arm ? "arm" : "pump";
}
const char* to_string(RigProfile r) {
  return r == RigProfile::ArmAndPump ? "arm+pump" : "grbl";
}

}  // namespace ink
