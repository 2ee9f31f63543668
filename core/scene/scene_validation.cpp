// Semantic checks of a scene: the limits that bound its work first, then sizes, placement,
// overlaps, references and parameters, each finding as (JSON path, reason).
#include "core/scene/scene_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "core/scene/geometry2d.h"
#include "core/scene/scene_io.h"  // paper_task_names()
#include "core/scene/scene_parameters.h"

namespace ink {

namespace {

struct Checker {
  std::vector<SceneIssue> out;
  void error(const std::string& f, const std::string& r) {
    out.push_back({SceneIssue::Severity::Error, f, r});
  }
  void warn(const std::string& f, const std::string& r) {
    out.push_back({SceneIssue::Severity::Warning, f, r});
  }
  void positive(double v, const std::string& f) {
    if (!(v > 0)) error(f, "must be > 0 (got " + fmt(v) + ")");
  }
  void non_negative(double v, const std::string& f) {
    if (!(v >= 0)) error(f, "must be >= 0 (got " + fmt(v) + ")");
  }
  /// lo < v <= hi (or lo <= v <= hi when zero_ok).
  void range(double v, double lo, double hi, const std::string& f, bool zero_ok = false) {
    const std::string why = range_problem(v, lo, hi, zero_ok);
    if (!why.empty()) error(f, why);
  }
  static std::string fmt(double v) { return format_number(v); }
  /// Every declared number of `item` within its range (scene_parameters.h).
  template <class Item>
  void ranges(const Item& item, const std::vector<ItemParameter<Item>>& params,
              const std::string& prefix) {
    for (const ItemParameter<Item>& q : params) {
      const std::string why = q.range_problem(q.get(item));
      if (!why.empty()) error(prefix + "." + q.path, why);
    }
  }
};

bool inside(const Workspace& ws, Vec2 p, double tol = 1e-9) {
  return p.x >= -tol && p.y >= -tol && p.x <= ws.size_x + tol && p.y <= ws.size_y + tol;
}

}  // namespace

std::vector<SceneIssue> scene_limit_issues(const Scene& s) {
  Checker c;
  // Counts first: a scene with absurdly many items is refused before any per-item work.
  auto count = [&](std::size_t n, std::size_t max, const char* field) {
    if (n > max)
      c.error(field, "more than " + std::to_string(max) + " entries (" + std::to_string(n) + ")");
  };
  count(s.electrodes.bars.size(), 4, "electrodes.bars");
  count(s.objects.size(), kMaxItems, "objects");
  count(s.zones.size(), kMaxItems, "forbidden_zones");
  count(s.strokes.size(), kMaxItems, "ink_strokes");
  count(s.task.oracle.size(), kMaxItems, "task.oracle");
  std::size_t stroke_points = 0;
  for (const auto& k : s.strokes) stroke_points += k.points.size();
  count(stroke_points, kMaxStrokePoints, "ink_strokes");
  for (std::size_t i = 0; i < s.zones.size() && i < kMaxItems; ++i)
    count(s.zones[i].points.size(), kMaxPolygonPoints,
          ("forbidden_zones[" + std::to_string(i) + "].points").c_str());
  if (!c.out.empty()) return c.out;

  const Workspace& ws = s.workspace;
  c.range(ws.size_x, 0, 10, "workspace.size[0]");
  c.range(ws.size_y, 0, 10, "workspace.size[1]");
  c.positive(ws.resolution, "workspace.resolution");
  if (ws.resolution > 0 &&
      (ws.size_x / ws.resolution > kMaxRasterSide || ws.size_y / ws.resolution > kMaxRasterSide))
    c.error("workspace.resolution",
            "raster would exceed " + std::to_string(kMaxRasterSide) + " pixels per side");
  if (ws.resolution > 0 && (ws.size_x / ws.resolution < 16 || ws.size_y / ws.resolution < 16))
    c.error("workspace.resolution", "raster would have fewer than 16 pixels per side");
  return c.out;
}

std::vector<SceneIssue> validate_scene(const Scene& s) {
  Checker c;
  c.out = scene_limit_issues(s);
  if (!c.out.empty()) return c.out;
  const Workspace& ws = s.workspace;

  // Electrodes: one bar per (side, polarity), positive sizes, inside, not overlapping.
  const auto& bars = s.electrodes.bars;
  if (bars.size() != 4)
    c.error("electrodes.bars", "expected exactly 4 bars, got " + std::to_string(bars.size()));
  int seen[2][2] = {{-1, -1}, {-1, -1}};
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const std::string p = "electrodes.bars[" + std::to_string(i) + "]";
    const Electrode& e = bars[i];
    c.ranges(e, electrode_parameters(), p);
    if (e.length > 0 && e.width > 0 &&
        (e.length < 2 * ws.resolution || e.width < 2 * ws.resolution))
      c.error(p, "bar smaller than 2 pixels of workspace.resolution");
    int& slot = seen[e.side == Side::Robot ? 0 : 1][e.polarity == Polarity::Positive ? 0 : 1];
    if (slot >= 0)
      c.error(p, std::string("second ") + (e.side == Side::Robot ? "robot" : "power") +
                     (e.polarity == Polarity::Positive ? "+" : "-") + " bar (first is bars[" +
                     std::to_string(slot) + "])");
    else
      slot = static_cast<int>(i);
    for (Vec2 q : electrode_corners(e))
      if (!inside(ws, q)) {
        c.error(p + ".center", "bar extends outside the workspace");
        break;
      }
    for (std::size_t k = 0; k < i; ++k)
      if (convex_overlap(electrode_corners(e), electrode_corners(bars[k])))
        c.error(p, "overlaps electrodes.bars[" + std::to_string(k) + "]");
  }
  bool all_roles =
      bars.size() == 4 && seen[0][0] >= 0 && seen[0][1] >= 0 && seen[1][0] >= 0 && seen[1][1] >= 0;
  if (all_roles && c.out.empty()) {
    Vec2 a0 = electrode_tip(bars[seen[0][0]], ws), a1 = electrode_tip(bars[seen[1][0]], ws);
    Vec2 b0 = electrode_tip(bars[seen[0][1]], ws), b1 = electrode_tip(bars[seen[1][1]], ws);
    bool cross = segments_intersect(a0, a1, b0, b1);
    if (cross != s.electrodes.inverted)
      c.error("electrodes.inverted",
              cross ? "false, but the straight A (robot+ to power+) and B (robot- to power-) "
                      "connections cross: set true"
                    : "true, but the straight A and B connections do not cross: set false");
  }

  std::set<std::string> ids;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    const std::string p = "objects[" + std::to_string(i) + "]";
    if (o.id.empty())
      c.error(p + ".id", "must not be empty");
    else if (!ids.insert(o.id).second)
      c.error(p + ".id", "duplicate id \"" + o.id + "\"");
    c.ranges(o, object_parameters(o.kind), p);
    if (o.kind == ObjectKind::Ramp) {
      if (o.size.z > 0 && o.slope_length > 0) {
        double g = o.size.z / o.slope_length;
        if (g > s.planner.max_slope)
          c.warn(p + ".slope_length",
                 "slope " + Checker::fmt(g) + " is steeper than planner.max_slope " +
                     Checker::fmt(s.planner.max_slope) + ": ink cannot be drawn up it");
        if (o.size.z < s.planner.insulation_height)
          c.warn(p + ".height", "deck lower than planner.insulation_height " +
                                    Checker::fmt(s.planner.insulation_height) +
                                    ": it cannot bridge ink or a forbidden zone");
      }
    }
    bool ok_size = o.size.x > 0 && o.size.y > 0;
    if (ok_size)
      for (Vec2 q : object_corners(o))
        if (!inside(ws, q)) {
          c.error(p + ".pose", "object footprint extends outside the workspace");
          break;
        }
  }

  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    const ForbiddenZone& z = s.zones[i];
    const std::string p = "forbidden_zones[" + std::to_string(i) + "]";
    if (z.shape == ZoneShape::Rect) {
      c.ranges(z, rect_zone_parameters(), p);
    } else if (z.points.size() < 3) {
      c.error(p + ".points", "a polygon needs at least 3 points");
      continue;
    }
    for (Vec2 q : z.polygon())
      if (!inside(ws, q)) {
        c.error(p, "zone extends outside the workspace");
        break;
      }
  }
  if (s.waste) {
    c.ranges(*s.waste, waste_parameters(), "waste_zone");
    if (!(s.waste->min.x < s.waste->max.x && s.waste->min.y < s.waste->max.y))
      c.error("waste_zone", "min must be below max in x and y");
    if (!inside(ws, s.waste->min) || !inside(ws, s.waste->max))
      c.error("waste_zone", "zone extends outside the workspace");
  }
  for (std::size_t i = 0; i < s.strokes.size(); ++i) {
    const InkStroke& k = s.strokes[i];
    const std::string p = "ink_strokes[" + std::to_string(i) + "]";
    c.ranges(k, stroke_parameters(), p);
    if (k.points.size() < 2) c.error(p + ".points", "a stroke needs at least 2 points");
    for (std::size_t j = 0; j < k.points.size(); ++j)
      if (!inside(ws, {k.points[j].x, k.points[j].y}) || k.points[j].z < -1e-6) {
        c.error(p + ".points[" + std::to_string(j) + "]", "point outside the workspace");
        break;
      }
  }
  if (!s.task.name.empty()) {
    const auto& names = paper_task_names();
    if (std::find(names.begin(), names.end(), s.task.name) == names.end())
      c.error("task.name", "unknown task \"" + s.task.name + "\"");
  }
  if (s.task.steps < -1)
    c.error("task.steps", "must be >= 0 (or -1 for the number of movable objects)");
  for (std::size_t i = 0; i < s.task.oracle.size(); ++i) {
    const auto& a = s.task.oracle[i];
    const std::string p = "task.oracle[" + std::to_string(i) + "]";
    int idx = s.find_object(a.object);
    if (idx < 0)
      c.error(p + ".object", "no object with id \"" + a.object + "\"");
    else if (!s.objects[idx].movable)
      c.error(p + ".object", "object \"" + a.object + "\" is not movable");
    if (!inside(ws, {a.place.x, a.place.y}))
      c.error(p + ".place", "place pose outside the workspace");
  }
  // The oracle's picks in order (each object then moved to its place): the open fingers need
  // room beside what still stands, or the simulated pick closes above the object on nothing.
  const GraspRule rule;
  for (const BlockedPick& b : blocked_oracle_picks(s, s.task.oracle, rule)) {
    const Object& o = s.objects[static_cast<std::size_t>(b.object)];
    const std::string& by = s.objects[static_cast<std::size_t>(b.blocker)].id;
    c.warn("task.oracle[" + std::to_string(b.step) + "].object",
           "an open fingertip of the pick of \"" + o.id + "\" (top " +
               Checker::fmt(std::round(1000 * (o.z + object_height_at(o, {o.pose.x, o.pose.y})))) +
               " mm) lands on \"" + by + "\", which is not at least " +
               Checker::fmt(1000 * (rule.min_engagement + rule.finger_clearance)) +
               " mm lower: the gripper closes above it on nothing (move \"" + by +
               "\" first, or the two apart)");
  }
  // The scene-wide numbers' ranges are declared once (scene_parameters.h); the relations
  // between them are checked here.
  for (const SceneParameter& p : scene_parameters()) {
    const std::string why = p.range_problem(p.get(s));
    if (!why.empty()) c.error(p.key, why);
  }
  if (s.reward.weight_a + s.reward.weight_b <= 0) c.error("reward", "weights must not both be 0");
  const PlannerParams& pp = s.planner;
  if (!(pp.max_slope > pp.min_slope))
    c.error("planner.max_slope", "must be greater than planner.min_slope");
  c.range(s.robot.reach, 0, 10, "robot.reach");
  c.non_negative(s.robot.grasp_reach_min, "robot.grasp_reach[0]");
  if (!(s.robot.grasp_reach_max > s.robot.grasp_reach_min))
    c.error("robot.grasp_reach[1]", "must be greater than robot.grasp_reach[0]");
  else if (s.robot.grasp_reach_max > s.robot.reach)
    c.error("robot.grasp_reach[1]", "must not exceed robot.reach");
  return c.out;
}

}  // namespace ink
