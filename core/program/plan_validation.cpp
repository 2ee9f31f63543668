#include "core/program/plan_validation.h"

#include <cmath>
#include <functional>
#include <memory>

#include "core/util/error.h"

namespace ink {
namespace {

class Checker {
 public:
  Checker(const DrawingPlan& plan, const MotionLimits& l) : plan_(plan), l_(l) {}
  std::vector<PlanIssue> out;

  void error(const std::string& f, const std::string& r) { out.push_back({f, r}); }

  void point(Vec2 p, const std::string& f) {
    const Workspace& ws = plan_.scene.workspace;
    if (!(p.x >= 0 && p.y >= 0 && p.x <= ws.size_x && p.y <= ws.size_y)) {
      error(f, "outside the workspace (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")");
      return;
    }
    const RobotPlacement& r = plan_.scene.robot;
    const double d = std::hypot(p.x - r.base.x, p.y - r.base.y);
    if (d > r.reach)
      error(f, "out of reach: " + std::to_string(d) + " m from the robot base axis (reach " +
                   std::to_string(r.reach) + " m)");
  }

  void run(const std::function<const Terrain&(std::size_t)>& terrain_at, const ProgramOptions& po) {
    if (!(plan_.travel_height >= l_.min_travel_height))
      error("travel_height", "must be at least " + std::to_string(l_.min_travel_height) + " m");
    if (!(plan_.approach_speed > 0 && plan_.approach_speed <= l_.max_approach_speed))
      error("approach_speed", "must be in (0, " + std::to_string(l_.max_approach_speed) + "] m/s");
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
        error(f + ".speed", "must be in (0, " + std::to_string(l_.max_draw_speed) + "] m/s");
      if (!(t.flow > 0 && t.flow <= 1)) error(f + ".flow", "must be in (0, 1]");
      if (t.points.size() < 2) error(f + ".points", "a stroke needs at least 2 points");
      const Terrain& ter = terrain_at(i);
      const std::size_t before = out.size();
      for (std::size_t k = 0; k < t.points.size(); ++k)
        point({t.points[k].x, t.points[k].y}, f + ".points[" + std::to_string(k) + "]");
      if (out.size() != before) continue;  // z is meaningless off the table
      for (std::size_t k = 0; k + 1 < t.points.size(); ++k) {
        const Vec3& a = t.points[k];
        const Vec3& b = t.points[k + 1];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        const int n = std::max(1, static_cast<int>(std::ceil(len / l_.sample_step)));
        for (int j = 0; j <= n; ++j) {
          const double u = double(j) / n;
          const Vec3 p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
          const double h = ter.height_at({p.x, p.y});
          if (p.z < h - l_.z_tolerance) {
            error(f + ".points[" + std::to_string(j == n ? k + 1 : k) + "]",
                  "z " + std::to_string(p.z) + " m is below the surface " + std::to_string(h) +
                      " m (tolerance " + std::to_string(l_.z_tolerance) + " m)");
            break;
          }
        }
      }
    }
    if (!out.empty()) return;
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
};

}  // namespace

std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const MotionLimits& limits,
                                     const ProgramOptions& program) {
  Checker c(plan, limits);
  std::unique_ptr<Terrain> ter;
  std::size_t built_for = 0;
  bool moved = true;
  c.run(
      [&](std::size_t step) -> const Terrain& {
        for (std::size_t i = built_for; i < step; ++i)
          if (plan.steps[i].kind == PlanStep::Kind::PickPlace) moved = true;
        if (!ter || moved)
          ter = std::make_unique<Terrain>(build_terrain(scene_before_step(plan, step)));
        moved = false;
        built_for = step;
        return *ter;
      },
      program);
  return c.out;
}

std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const Terrain& terrain,
                                     const MotionLimits& limits, const ProgramOptions& program) {
  Checker c(plan, limits);
  c.run([&](std::size_t) -> const Terrain& { return terrain; }, program);
  return c.out;
}

std::string format_issues(const std::vector<PlanIssue>& issues) {
  std::string s;
  for (const PlanIssue& i : issues) s += (s.empty() ? "" : "\n") + i.field + ": " + i.reason;
  return s;
}

}  // namespace ink
