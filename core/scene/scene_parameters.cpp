#include "core/scene/scene_parameters.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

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

namespace {

using U = ParameterUnit;
constexpr double kMaxSize = 10;     // m: the largest workspace
constexpr double kTurn = 2 * M_PI;  // yaws within one turn either way
constexpr double kMaxHeight = 1;    // m: objects and ramp decks
constexpr double kMaxBarWidth = 1;  // m
constexpr double kMaxThin = 0.05;   // m: bar thickness, stroke width

#define INK_ITEM(Item, key, path, label, unit, lo, hi, inclusive, member)                      \
  ItemParameter<Item> {                                                                        \
    key, path, label, unit, lo, hi, inclusive, [](const Item& i) { return double(i.member); }, \
        [](Item& i, double v) { i.member = v; }                                                \
  }

std::vector<ItemParameter<Object>> object_list(ObjectKind kind) {
  std::vector<ItemParameter<Object>> l = {
      INK_ITEM(Object, "x", "pose.x", "x", U::Length, 0, kMaxSize, true, pose.x),
      INK_ITEM(Object, "y", "pose.y", "y", U::Length, 0, kMaxSize, true, pose.y),
      INK_ITEM(Object, "yaw", "pose.yaw", "yaw", U::Angle, -kTurn, kTurn, true, pose.yaw),
      INK_ITEM(Object, "z", "z", "base height z", U::Length, 0, kMaxHeight, true, z),
  };
  switch (kind) {
    case ObjectKind::Ramp:
      l.push_back(
          INK_ITEM(Object, "size.y", "width", "width", U::Length, 0, kMaxSize, false, size.y));
      l.push_back(INK_ITEM(Object, "size.z", "height", "deck height", U::Length, 0, kMaxHeight,
                           false, size.z));
      // The total length (size.x) follows the deck and the slopes.
      l.push_back({"deck_length", "deck_length", "deck length", U::Length, 0, kMaxSize, false,
                   [](const Object& o) { return o.deck_length; },
                   [](Object& o, double v) {
                     o.deck_length = v;
                     o.size.x = v + 2 * o.slope_length;
                   }});
      l.push_back({"slope_length", "slope_length", "slope length", U::Length, 0, kMaxSize, false,
                   [](const Object& o) { return o.slope_length; },
                   [](Object& o, double v) {
                     o.slope_length = v;
                     o.size.x = o.deck_length + 2 * v;
                   }});
      break;
    case ObjectKind::Prism:
      l.push_back(INK_ITEM(Object, "size.x", "size[0]", "ridge length", U::Length, 0, kMaxSize,
                           false, size.x));
      l.push_back(INK_ITEM(Object, "size.y", "size[1]", "base width", U::Length, 0, kMaxSize, false,
                           size.y));
      l.push_back(
          INK_ITEM(Object, "size.z", "size[2]", "height", U::Length, 0, kMaxHeight, false, size.z));
      break;
    default:
      l.push_back(
          INK_ITEM(Object, "size.x", "size[0]", "size x", U::Length, 0, kMaxSize, false, size.x));
      l.push_back(
          INK_ITEM(Object, "size.y", "size[1]", "size y", U::Length, 0, kMaxSize, false, size.y));
      l.push_back(
          INK_ITEM(Object, "size.z", "size[2]", "height", U::Length, 0, kMaxHeight, false, size.z));
  }
  return l;
}

}  // namespace

const std::vector<ItemParameter<Object>>& object_parameters(ObjectKind kind) {
  static const std::vector<ItemParameter<Object>> cuboid = object_list(ObjectKind::Cuboid),
                                                  prism = object_list(ObjectKind::Prism),
                                                  ramp = object_list(ObjectKind::Ramp);
  return kind == ObjectKind::Ramp ? ramp : kind == ObjectKind::Prism ? prism : cuboid;
}

const std::vector<ItemParameter<ForbiddenZone>>& rect_zone_parameters() {
  static const std::vector<ItemParameter<ForbiddenZone>> l = {
      INK_ITEM(ForbiddenZone, "x", "center[0]", "x", U::Length, 0, kMaxSize, true, center.x),
      INK_ITEM(ForbiddenZone, "y", "center[1]", "y", U::Length, 0, kMaxSize, true, center.y),
      INK_ITEM(ForbiddenZone, "yaw", "yaw", "yaw", U::Angle, -kTurn, kTurn, true, center.yaw),
      INK_ITEM(ForbiddenZone, "size.x", "size[0]", "size x", U::Length, 0, kMaxSize, false, size.x),
      INK_ITEM(ForbiddenZone, "size.y", "size[1]", "size y", U::Length, 0, kMaxSize, false, size.y),
  };
  return l;
}

const std::vector<ItemParameter<Electrode>>& electrode_parameters() {
  static const std::vector<ItemParameter<Electrode>> l = {
      INK_ITEM(Electrode, "x", "center[0]", "x", U::Length, 0, kMaxSize, true, center.x),
      INK_ITEM(Electrode, "y", "center[1]", "y", U::Length, 0, kMaxSize, true, center.y),
      INK_ITEM(Electrode, "yaw", "yaw", "yaw", U::Angle, -kTurn, kTurn, true, yaw),
      INK_ITEM(Electrode, "length", "length", "length", U::Length, 0, kMaxSize, false, length),
      INK_ITEM(Electrode, "width", "width", "width", U::Length, 0, kMaxBarWidth, false, width),
      INK_ITEM(Electrode, "thickness", "thickness", "thickness", U::Length, 0, kMaxThin, true,
               thickness),
  };
  return l;
}

const std::vector<ItemParameter<WasteZone>>& waste_parameters() {
  static const std::vector<ItemParameter<WasteZone>> l = {
      INK_ITEM(WasteZone, "min.x", "min[0]", "min x", U::Length, 0, kMaxSize, true, min.x),
      INK_ITEM(WasteZone, "min.y", "min[1]", "min y", U::Length, 0, kMaxSize, true, min.y),
      INK_ITEM(WasteZone, "max.x", "max[0]", "max x", U::Length, 0, kMaxSize, true, max.x),
      INK_ITEM(WasteZone, "max.y", "max[1]", "max y", U::Length, 0, kMaxSize, true, max.y),
  };
  return l;
}

const std::vector<ItemParameter<InkStroke>>& stroke_parameters() {
  static const std::vector<ItemParameter<InkStroke>> l = {
      INK_ITEM(InkStroke, "width", "width", "ink width", U::Length, 0, kMaxThin, false, width),
  };
  return l;
}

#undef INK_ITEM

namespace {

template <class Item>
bool unit_in(const std::vector<ItemParameter<Item>>& params, const std::string& rest,
             ParameterUnit* unit) {
  for (const ItemParameter<Item>& p : params)
    if (rest == p.path) return *unit = p.unit, true;
  return false;
}

/// When `field` is "<list>[i].<rest>" with i < n: i and rest.
bool indexed(const std::string& field, const std::string& list, std::size_t n, std::size_t* i,
             std::string* rest) {
  if (field.compare(0, list.size() + 1, list + "[") != 0) return false;
  const std::size_t close = field.find("].", list.size() + 1);
  if (close == std::string::npos) return false;
  try {
    *i = std::stoul(field.substr(list.size() + 1, close - list.size() - 1));
  } catch (const std::exception&) {
    return false;
  }
  *rest = field.substr(close + 2);
  return *i < n;
}

}  // namespace

bool declared_unit(const Scene& scene, const std::string& field, ParameterUnit* unit) {
  for (const SceneParameter& p : scene_parameters())
    if (field == p.key) return *unit = p.unit, true;
  std::size_t i = 0;
  std::string rest;
  if (indexed(field, "objects", scene.objects.size(), &i, &rest))
    return unit_in(object_parameters(scene.objects[i].kind), rest, unit);
  if (indexed(field, "forbidden_zones", scene.zones.size(), &i, &rest))
    return scene.zones[i].shape == ZoneShape::Rect && unit_in(rect_zone_parameters(), rest, unit);
  if (indexed(field, "electrodes.bars", scene.electrodes.bars.size(), &i, &rest))
    return unit_in(electrode_parameters(), rest, unit);
  if (indexed(field, "ink_strokes", scene.strokes.size(), &i, &rest))
    return unit_in(stroke_parameters(), rest, unit);
  const std::string waste = "waste_zone.";
  if (scene.waste && field.compare(0, waste.size(), waste) == 0)
    return unit_in(waste_parameters(), field.substr(waste.size()), unit);
  return false;
}

}  // namespace ink
