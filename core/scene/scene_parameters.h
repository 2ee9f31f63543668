#pragma once
// The scene's numbers declared once: key, label, unit and range (and for the scene-wide ones,
// reward, ink and planner, the default). Validation checks these ranges, the app's Properties
// dock builds its fields (label, unit, range) from them and the docs list them, so the three
// never disagree. Scene-wide: scene_parameters(); per item: object_parameters(kind),
// rect_zone_parameters(), electrode_parameters(), waste_parameters(), stroke_parameters().

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// How a parameter is stored (SI) and shown.
enum class ParameterUnit {
  Length,  ///< metres, shown in mm
  Angle,   ///< radians, shown in degrees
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

/// One number of a scene item (an object, zone, electrode bar, the waste zone, a stroke).
template <class Item>
struct ItemParameter {
  const char* key;    ///< the field's name, shared by the kinds that have it: "x", "size.z"
  const char* path;   ///< its JSON path inside the item, as validation names it: "size[2]"
  const char* label;  ///< for a person: "deck height"
  ParameterUnit unit;
  double min, max;     ///< SI
  bool min_inclusive;  ///< min itself allowed (else only values above it)
  double (*get)(const Item&);
  void (*set)(Item&, double);  ///< keeps the item's own invariants (a ramp's length)
  /// "" when `v` lies in the range, else the reason in SI.
  std::string range_problem(double v) const {
    return ink::range_problem(v, min, max, min_inclusive);
  }
};

/// x, y, yaw, z and the sizes of an object of `kind` (a ramp: width, deck height, deck and
/// slope length; its total length follows from them). Positions and sizes are bounded by the
/// largest workspace (10 m); validation checks the footprint against the real one.
const std::vector<ItemParameter<Object>>& object_parameters(ObjectKind kind);
/// x, y, yaw and size of a rectangular forbidden zone (a polygon has its points instead).
const std::vector<ItemParameter<ForbiddenZone>>& rect_zone_parameters();
/// x, y, yaw, length, width and thickness of an electrode bar.
const std::vector<ItemParameter<Electrode>>& electrode_parameters();
/// The waste zone's corners.
const std::vector<ItemParameter<WasteZone>>& waste_parameters();
/// A drawn stroke's width.
const std::vector<ItemParameter<InkStroke>>& stroke_parameters();

/// The declared unit of a number at `field`, a path as validation names it ("reward.mu",
/// "objects[3].size[2]", "electrodes.bars[1].yaw", "waste_zone.min[0]"); false when no
/// declaration covers it (the workspace, the robot, the oracle, points).
bool declared_unit(const Scene& scene, const std::string& field, ParameterUnit* unit);

}  // namespace ink
