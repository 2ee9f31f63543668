#include "core/scene/scene_parameters.h"

#include <cstdio>

namespace ink {

std::string format_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string range_problem(double v, double lo, double hi, bool lo_inclusive) {
  if (lo_inclusive ? !(v >= lo) : !(v > lo))
    return std::string("must be ") + (lo_inclusive ? ">= " : "> ") + format_number(lo) + " (got " +
           format_number(v) + ")";
  if (!(v <= hi)) return "must be at most " + format_number(hi) + " (got " + format_number(v) + ")";
  return {};
}

std::string SceneParameter::range_problem(double v) const {
  return ink::range_problem(v, min, max, min_inclusive);
}

const std::vector<SceneParameter>& scene_parameters() {
  using U = ParameterUnit;
#define INK_PARAM(key, label, unit, lo, hi, inclusive, member)                            \
  SceneParameter {                                                                        \
    key, label, unit, lo, hi, inclusive, [](const Scene& s) { return double(s.member); }, \
        [](Scene& s, double v) { s.member = v; }                                          \
  }
  static const std::vector<SceneParameter> list = {
      INK_PARAM("reward.mu", "reward mu", U::Plain, 0, 100, false, reward.mu),
      INK_PARAM("reward.weight_a", "weight A", U::Plain, 0, 100, true, reward.weight_a),
      INK_PARAM("reward.weight_b", "weight B", U::Plain, 0, 100, true, reward.weight_b),
      INK_PARAM("ink.width", "ink width", U::Length, 0, 0.05, false, ink.width),
      INK_PARAM("ink.sheet_resistance", "sheet resistance (ohm/sq)", U::Plain, 0, 1e6, false,
                ink.sheet_resistance),
      INK_PARAM("ink.wet_thickness", "wet film thickness", U::Length, 0, 0.01, false,
                ink.wet_thickness),
      INK_PARAM("planner.min_slope", "min slope (rise/run)", U::Plain, 0, 100, true,
                planner.min_slope),
      INK_PARAM("planner.max_slope", "max slope (rise/run)", U::Plain, 0, 100, false,
                planner.max_slope),
      INK_PARAM("planner.clearance_margin", "clearance margin", U::Length, 0, 0.05, true,
                planner.clearance_margin),
      INK_PARAM("planner.insulation_height", "insulation height", U::Length, 0, 0.1, true,
                planner.insulation_height),
      INK_PARAM("planner.groove_spacing", "groove spacing (paper planner)", U::Length, 0, 1, false,
                planner.groove_spacing),
  };
#undef INK_PARAM
  return list;
}

}  // namespace ink
