#pragma once
// The scene-wide numbers (reward, ink, planner) declared once: key, label, unit, range and
// default. Validation checks these ranges, the app's Properties dock builds its fields (label,
// unit, range) from them and the docs list them, so the three never disagree.

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// How a parameter is stored (SI) and shown.
enum class ParameterUnit {
  Length,  ///< metres, shown in mm
  Plain,   ///< a number without unit (or its own, named in the label)
};

struct SceneParameter {
  const char* key;    ///< the JSON path, as validation messages name it: "ink.width"
  const char* label;  ///< for a person: "ink width"
  ParameterUnit unit;
  double min, max;     ///< SI
  bool min_inclusive;  ///< min itself allowed (else only values above it)
  double (*get)(const Scene&);
  void (*set)(Scene&, double);
  /// The default of a new scene (Scene{}).
  double default_value() const { return get(Scene{}); }
  /// "" when `v` lies in the range, else the reason in SI ("must be > 0 (got -0.004)").
  std::string range_problem(double v) const;
};

/// "" when lo < v <= hi (lo <= v when `lo_inclusive`), else the reason: "must be > 0 (got
/// -0.004)" or "must be at most 0.05 (got 0.2)": the wording of every range finding.
std::string range_problem(double v, double lo, double hi, bool lo_inclusive);
/// A number as findings show it (printf %g).
std::string format_number(double v);

/// reward.mu, reward.weight_a, reward.weight_b, ink.width, ink.sheet_resistance,
/// ink.wet_thickness, planner.min_slope, planner.max_slope, planner.clearance_margin,
/// planner.insulation_height, planner.groove_spacing: in that order.
const std::vector<SceneParameter>& scene_parameters();

}  // namespace ink
