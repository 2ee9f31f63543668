#include "core/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ink {

std::vector<Vec2> ForbiddenZone::polygon() const {
  if (shape == ZoneShape::Polygon) return points;
  const double c = std::cos(center.yaw), s = std::sin(center.yaw);
  const double hx = size.x / 2, hy = size.y / 2;
  std::vector<Vec2> out;
  for (auto [u, v] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
    out.push_back({center.x + c * u - s * v, center.y + s * u + c * v});
  return out;
}

const Electrode& Scene::electrode(Side side, Polarity polarity) const {
  for (const auto& e : electrodes.bars)
    if (e.side == side && e.polarity == polarity) return e;
  throw std::out_of_range("scene has no such electrode");
}

int Scene::episode_steps() const {
  if (task.steps >= 0) return task.steps;
  int n = 0;
  for (const auto& o : objects) n += o.movable ? 1 : 0;
  return n;
}

int Scene::find_object(const std::string& id) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].id == id) return static_cast<int>(i);
  return -1;
}

const char* to_string(ObjectKind k) {
  switch (k) {
    case ObjectKind::Cuboid:
      return "cuboid";
    case ObjectKind::Prism:
      return "prism";
    case ObjectKind::Ramp:
      return "ramp";
  }
  return "?";
}

const std::vector<ObjectKindInfo>& all_object_kinds() {
  static const std::vector<ObjectKindInfo> list = {
      {ObjectKind::Cuboid, "Cuboid", "a cuboid obstacle"},
      {ObjectKind::Prism, "Prism", "a triangular prism (ridge along its x)"},
      {ObjectKind::Ramp, "Ramp", "a ramp (arrow: travel direction)"}};
  return list;
}

const char* to_string(CircuitId c) {
  return c == CircuitId::A ? "A" : "B";
}

Vec2 electrode_tip(const Electrode& e, const Workspace& ws) {
  const double hx = e.length / 2;
  Vec2 a{e.center.x + std::cos(e.yaw) * hx, e.center.y + std::sin(e.yaw) * hx};
  Vec2 b{e.center.x - std::cos(e.yaw) * hx, e.center.y - std::sin(e.yaw) * hx};
  const double cx = ws.size_x / 2, cy = ws.size_y / 2;
  const double da = std::hypot(a.x - cx, a.y - cy), db = std::hypot(b.x - cx, b.y - cy);
  return da <= db ? a : b;
}

namespace {
std::array<Vec2, 4> rect_corners(Vec2 c, double yaw, double sx, double sy) {
  const double cs = std::cos(yaw), sn = std::sin(yaw), hx = sx / 2, hy = sy / 2;
  std::array<Vec2, 4> out;
  const double us[4] = {-hx, hx, hx, -hx}, vs[4] = {-hy, -hy, hy, hy};
  for (int i = 0; i < 4; ++i)
    out[i] = {c.x + cs * us[i] - sn * vs[i], c.y + sn * us[i] + cs * vs[i]};
  return out;
}
}  // namespace

std::array<Vec2, 4> electrode_corners(const Electrode& e) {
  return rect_corners(e.center, e.yaw, e.length, e.width);
}

bool within_grasp_reach(const RobotPlacement& robot, Vec2 p) {
  const double d = std::hypot(p.x - robot.base.x, p.y - robot.base.y);
  return d >= robot.grasp_reach_min && d <= robot.grasp_reach_max;
}

double object_length(const Object& o) {
  return o.kind == ObjectKind::Ramp ? o.deck_length + 2 * o.slope_length : o.size.x;
}

int rotational_symmetry(const Object& o) {
  if (o.kind == ObjectKind::Cuboid && std::fabs(o.size.x - o.size.y) < 1e-9) return 4;
  return 2;
}

std::array<Vec2, 4> object_corners(const Object& o) {
  return rect_corners({o.pose.x, o.pose.y}, o.pose.yaw, object_length(o), o.size.y);
}

double grasp_tip_height(double height, const GraspRule& r) {
  const double lo = r.finger_clearance, hi = height - r.min_engagement;
  return std::max({height - r.grasp_depth, 0.5 * (lo + hi), lo});
}

Pose2 oracle_pick(const Object& o) {
  const double turn = object_length(o) < o.size.y ? 1.5707963267948966 : 0.0;  // pi / 2
  return {o.pose.x, o.pose.y, o.pose.yaw + turn};
}

int pick_finger_blocker(const Scene& s, int i, Pose2 pick, const GraspRule& rule) {
  const Object& o = s.objects.at(static_cast<std::size_t>(i));
  const double limit =
      o.z + object_height_at(o, {pick.x, pick.y}) - rule.min_engagement - rule.finger_clearance;
  for (double side : {-1.0, 1.0}) {
    const Vec2 tip{pick.x - side * rule.finger_reach * std::sin(pick.yaw),
                   pick.y + side * rule.finger_reach * std::cos(pick.yaw)};
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      const double h = object_height_at(s.objects[k], tip);
      if (static_cast<int>(k) != i && h >= 0 && s.objects[k].z + h > limit)
        return static_cast<int>(k);
    }
  }
  return -1;
}

std::vector<BlockedPick> blocked_oracle_picks(const Scene& s,
                                              const std::vector<OracleAction>& oracle,
                                              const GraspRule& rule) {
  std::vector<BlockedPick> out;
  Scene now = s;
  for (std::size_t step = 0; step < oracle.size(); ++step) {
    const int i = now.find_object(oracle[step].object);
    if (i < 0) break;
    Object& o = now.objects[static_cast<std::size_t>(i)];
    const int k = pick_finger_blocker(now, i, oracle_pick(o), rule);
    if (k >= 0) out.push_back({static_cast<int>(step), i, k});
    o.pose = oracle[step].place;
  }
  return out;
}

double object_height_at(const Object& o, Vec2 p) {
  const double dx = p.x - o.pose.x, dy = p.y - o.pose.y;
  const double c = std::cos(o.pose.yaw), s = std::sin(o.pose.yaw);
  const double u = std::abs(c * dx + s * dy), v = std::abs(-s * dx + c * dy);
  const double hl = object_length(o) / 2, hw = o.size.y / 2;
  if (u > hl || v > hw) return -1;
  switch (o.kind) {
    case ObjectKind::Cuboid:
      return o.size.z;
    case ObjectKind::Prism:
      return o.size.z * (1.0 - v / hw);
    case ObjectKind::Ramp: {
      const double hd = o.deck_length / 2;
      if (u <= hd) return o.size.z;
      return o.size.z * (1.0 - (u - hd) / o.slope_length);
    }
  }
  return -1;
}

Object make_ramp(const std::string& id, Pose2 pose, double width, double height, double deck_length,
                 double slope_length) {
  Object o;
  o.id = id;
  o.kind = ObjectKind::Ramp;
  o.pose = pose;
  o.size = {deck_length + 2 * slope_length, width, height};
  o.deck_length = deck_length;
  o.slope_length = slope_length;
  o.color = {235, 200, 60};
  return o;
}

std::vector<Electrode> default_electrodes(const Workspace& ws, bool inverted) {
  const double len = 0.06, margin = 0.005;
  const double y_hi = ws.size_y * 2.0 / 3.0, y_lo = ws.size_y / 3.0;
  auto bar = [&](Side side, Polarity pol, double y) {
    Electrode e;
    e.side = side;
    e.polarity = pol;
    e.length = len;
    e.center = {side == Side::Robot ? margin + len / 2 : ws.size_x - margin - len / 2, y};
    e.color = pol == Polarity::Positive ? Color{200, 120, 60} : Color{150, 150, 165};
    return e;
  };
  return {bar(Side::Robot, Polarity::Positive, y_hi), bar(Side::Robot, Polarity::Negative, y_lo),
          bar(Side::Power, Polarity::Positive, inverted ? y_lo : y_hi),
          bar(Side::Power, Polarity::Negative, inverted ? y_hi : y_lo)};
}

Scene make_empty_scene(bool inverted) {
  Scene s;
  s.electrodes.inverted = inverted;
  s.electrodes.bars = default_electrodes(s.workspace, inverted);
  return s;
}

}  // namespace ink
