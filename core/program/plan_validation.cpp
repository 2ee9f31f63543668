#include "core/program/plan_validation.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "core/program/scene_replay.h"
#include "core/util/error.h"

namespace ink {
namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

class Checker {
 public:
  Checker(const DrawingPlan& plan, const MotionLimits& l) : plan_(plan), l_(l) {}
  std::vector<PlanIssue> out;
  std::size_t found = 0;  ///< problems found, listed or not

  /// Lists a problem; beyond kMaxPlanIssues only counts it (finish() adds the count).
  void error(const std::string& f, const std::string& r) {
    if (found++ < kMaxPlanIssues)
      out.push_back({f, r});
    else if (found == kMaxPlanIssues + 1)
      first_unlisted_ = f;
  }
  void finish() {
    if (found <= kMaxPlanIssues) return;
    const std::size_t more = found - kMaxPlanIssues;
    out.push_back({first_unlisted_, "and " + std::to_string(more) + " more problem" +
                                        (more > 1 ? "s" : "") + " not listed (the first " +
                                        std::to_string(kMaxPlanIssues) + " are)"});
  }

  /// 0 = fine, 1 = outside the workspace, 2 = out of reach.
  int classify(Vec2 p, double* reach_dist = nullptr) const {
    const Workspace& ws = plan_.scene.workspace;
    if (!(p.x >= 0 && p.y >= 0 && p.x <= ws.size_x && p.y <= ws.size_y)) return 1;
    const RobotPlacement& r = plan_.scene.robot;
    const double d = std::hypot(p.x - r.base.x, p.y - r.base.y);
    if (reach_dist) *reach_dist = d;
    return d > r.reach ? 2 : 0;
  }
  std::string why(int kind, Vec2 p, double d) const {
    if (kind == 1) return "outside the workspace (" + fmt(p.x) + ", " + fmt(p.y) + ")";
    return "out of reach: " + fmt(d) + " m from the robot base axis (reach " +
           fmt(plan_.scene.robot.reach) + " m)";
  }
  void point(Vec2 p, const std::string& f) {
    double d = 0;
    const int k = classify(p, &d);
    if (k) error(f, why(k, p, d));
  }

  /// A run of stroke points [a, b] with the same problem is one message with its extent.
  void stroke_points(const InkTrace& t, const std::string& f) {
    std::size_t k = 0;
    while (k < t.points.size()) {
      double d = 0;
      const Vec2 p{t.points[k].x, t.points[k].y};
      const int kind = classify(p, &d);
      if (!kind) {
        ++k;
        continue;
      }
      std::size_t e = k;
      while (e + 1 < t.points.size() && classify({t.points[e + 1].x, t.points[e + 1].y}) == kind)
        ++e;
      const std::string at = f + ".points[" + std::to_string(k) + "]";
      if (e == k)
        error(at, why(kind, p, d));
      else
        error(at, "points[" + std::to_string(k) + "] to points[" + std::to_string(e) + "] (" +
                      std::to_string(e - k + 1) + " points) " + why(kind, p, d) + " at the first");
      k = e + 1;
    }
  }

  /// z along the stroke, sampled every sample_step; a run of samples below the surface is one
  /// message naming the points it spans, its length and its deepest sample.
  template <class Height>
  void stroke_z(const InkTrace& t, const std::string& f, const Height& height) {
    bool in_run = false;
    std::size_t run_a = 0, run_b = 0;
    double run_len = 0, worst = 0, worst_z = 0, worst_h = 0;
    Vec3 last{};
    auto close = [&]() {
      if (!in_run) return;
      in_run = false;
      const std::string at = f + ".points[" + std::to_string(run_a) + "]";
      const std::string deepest = "z " + fmt(worst_z) + " m is below the surface " + fmt(worst_h) +
                                  " m (tolerance " + fmt(l_.z_tolerance) + " m)";
      if (run_a == run_b && run_len == 0)
        error(at, deepest);
      else
        error(at, "points[" + std::to_string(run_a) + "] to points[" + std::to_string(run_b) +
                      "]: below the surface over " + fmt(run_len) + " m; deepest: " + deepest);
    };
    for (std::size_t k = 0; k + 1 < t.points.size(); ++k) {
      const Vec3& a = t.points[k];
      const Vec3& b = t.points[k + 1];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const int n = std::max(1, static_cast<int>(std::ceil(len / l_.sample_step)));
      for (int j = k == 0 ? 0 : 1; j <= n; ++j) {  // a segment's first sample is the last one's
        const double u = double(j) / n;
        const Vec3 p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
        const double h = height(p);
        const std::size_t near = 2 * j <= n ? k : k + 1;
        if (p.z < h - l_.z_tolerance) {
          if (!in_run) {
            in_run = true;
            run_a = near;
            run_len = 0;
            worst = -1;
          } else {
            run_len += std::hypot(p.x - last.x, p.y - last.y);
          }
          run_b = near;
          if (h - p.z > worst) {
            worst = h - p.z;
            worst_z = p.z;
            worst_h = h;
          }
          last = p;
        } else {
          close();
        }
      }
    }
    close();
  }

  /// `surface(i, p)`: the surface height under p before step i (steps come in order).
  void run(const std::function<double(std::size_t, Vec2)>& surface, const ProgramOptions& po) {
    if (!(plan_.travel_height >= l_.min_travel_height))
      error("travel_height", "must be at least " + fmt(l_.min_travel_height) + " m");
    if (!(plan_.approach_speed > 0 && plan_.approach_speed <= l_.max_approach_speed))
      error("approach_speed", "must be in (0, " + fmt(l_.max_approach_speed) + "] m/s");
    for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
      const PlanStep& s = plan_.steps[i];
      const std::string f = "steps[" + std::to_string(i) + "]";
      if (s.kind == PlanStep::Kind::PickPlace) {
        if (plan_.scene.find_object(s.pick_place.object) < 0)
          error(f + ".object", "no object \"" + s.pick_place.object + "\" in the scene");
        point({s.pick_place.pick.x, s.pick_place.pick.y}, f + ".pick");
        point({s.pick_place.place.x, s.pick_place.place.y}, f + ".place");
        continue;
      }
      const InkTrace& t = s.stroke;
      if (!(t.speed > 0 && t.speed <= l_.max_draw_speed))
        error(f + ".speed", "must be in (0, " + fmt(l_.max_draw_speed) + "] m/s");
      if (!(t.flow > 0 && t.flow <= 1)) error(f + ".flow", "must be in (0, 1]");
      if (t.points.size() < 2) error(f + ".points", "a stroke needs at least 2 points");
      const std::size_t before = found;
      stroke_points(t, f);
      if (found != before) continue;  // z is meaningless off the table
      stroke_z(t, f, [&](const Vec3& p) { return surface(i, {p.x, p.y}); });
    }
    if (found > 0) return;
    try {
      const MachineProgram prog = make_program(plan_, po);
      for (std::size_t i = 0; i < prog.lines.size(); ++i) {
        const std::string why = grbl_line_problem(prog.lines[i].text);
        if (!why.empty()) error("program.lines[" + std::to_string(i) + "]", why);
      }
    } catch (const Error& e) {
      error(e.field(), e.reason());
    }
  }

 private:
  const DrawingPlan& plan_;
  MotionLimits l_;
  std::string first_unlisted_;
};

}  // namespace

std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const MotionLimits& limits,
                                     const ProgramOptions& program) {
  Checker c(plan, limits);
  // One scene advanced move by move, heights computed only under the strokes: the cost grows
  // with the plan's content, not with steps x the workspace's pixels.
  SceneReplay scene(plan.scene);
  std::size_t applied = 0;
  c.run(
      [&](std::size_t step, Vec2 p) {
        for (; applied < step; ++applied) scene.apply(plan.steps[applied]);
        return scene.terrain_height_at(p);
      },
      program);
  c.finish();
  return c.out;
}

std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const Terrain& terrain,
                                     const MotionLimits& limits, const ProgramOptions& program) {
  Checker c(plan, limits);
  c.run([&](std::size_t, Vec2 p) { return terrain.height_at(p); }, program);
  c.finish();
  return c.out;
}

std::string format_issues(const std::vector<PlanIssue>& issues) {
  std::string s;
  for (const PlanIssue& i : issues)
    s += (s.empty() ? "" : "\n") + escape_control(i.field) + ": " + escape_control(i.reason);
  return s;
}

}  // namespace ink
