#include "core/program/plan_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/planning/episode.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/scene/scene_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace ink {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Length of a 3D polyline.
double polyline_length(const std::vector<Vec3>& p) {
  double len = 0;
  for (std::size_t k = 1; k < p.size(); ++k)
    len += std::sqrt((p[k].x - p[k - 1].x) * (p[k].x - p[k - 1].x) +
                     (p[k].y - p[k - 1].y) * (p[k].y - p[k - 1].y) +
                     (p[k].z - p[k - 1].z) * (p[k].z - p[k - 1].z));
  return len;
}

/// a * b for planar poses (b expressed in a's frame).
Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, a.yaw + b.yaw};
}

/// a^-1 for a planar pose.
Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-(c * a.x + s * a.y), -(-s * a.x + c * a.y), -a.yaw};
}

/// Yaw wrapped into (-pi, pi].
double wrap(double yaw) {
  return std::remainder(yaw, 2 * kPi);
}

/// snprintf into a std::string.
template <typename... A>
std::string fmt(const char* f, A... args) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

std::string pose_text(const Pose2& p) {
  return fmt("(%.1f, %.1f) mm %.1f deg", p.x * 1000, p.y * 1000, wrap(p.yaw) * 180 / kPi);
}

}  // namespace

const char* to_string(PlanBuildStatus s) {
  switch (s) {
    case PlanBuildStatus::Ok:
      return "ok";
    case PlanBuildStatus::NoCircuit:
      return "no-circuit";
    case PlanBuildStatus::BadAction:
      return "bad-action";
    case PlanBuildStatus::InvalidScene:
      return "invalid-scene";
    case PlanBuildStatus::Cancelled:
      return "cancelled";
  }
  return "?";
}

int object_at_pick(const Scene& scene, const Pose2& pick) {
  int best = -1;
  double best_top = -1;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const Object& o = scene.objects[i];
    if (!o.movable) continue;
    const double h = object_height_at(o, {pick.x, pick.y});
    if (h < 0) continue;
    if (o.z + o.size.z > best_top) {
      best_top = o.z + o.size.z;
      best = i;
    }
  }
  return best;
}

std::vector<OracleAction> moves_from_actions(const Scene& scene,
                                             const std::vector<Action>& actions) {
  std::vector<OracleAction> out;
  Scene s = scene;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const Action& a = actions[i];
    const std::string f = "actions[" + std::to_string(i) + "]";
    int idx = a.object.empty() ? object_at_pick(s, a.pick) : s.find_object(a.object);
    if (idx < 0)
      throw Error("actions", f + (a.object.empty() ? ".pick" : ".object"),
                  a.object.empty() ? "no movable object under the pick pose " + pose_text(a.pick)
                                   : "no object \"" + a.object + "\" in the scene");
    const Object& o = s.objects[idx];
    // The object moves rigidly with the gripper: new pose = place * pick^-1 * old pose.
    Pose2 dest = compose(a.place, compose(inverse(a.pick), o.pose));
    dest.yaw = wrap(dest.yaw);
    OracleAction m;
    m.object = o.id;
    m.place = dest;
    out.push_back(m);
    s = apply_action(s, m);
  }
  return out;
}

PlanBuildResult build_plan(const Scene& scene, const std::vector<OracleAction>& moves,
                           const PlanBuilderOptions& options, const CancelToken* cancel,
                           const ProgressFn& progress) {
  PlanBuildResult r;
  r.plan.name = scene.name.empty() ? "plan" : scene.name;
  r.plan.scene = scene;
  r.plan.travel_height = options.travel_height;
  r.plan.approach_speed = options.approach_speed;
  for (const SceneIssue& is : validate_scene(scene))
    if (is.severity == SceneIssue::Severity::Error)
      r.messages.push_back(is.field + ": " + is.reason);
  if (!r.messages.empty()) {
    r.status = PlanBuildStatus::InvalidScene;
    return r;
  }
  if (progress) progress(0.0, "pick and place");
  // Pick/place steps: grasp each object at its pose just before the step.
  Scene s = scene;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const int idx = s.find_object(moves[k].object);
    if (idx < 0 || !s.objects[idx].movable) {
      r.messages.push_back("actions[" + std::to_string(k) + "].object: " +
                           (idx < 0 ? "no object \"" + moves[k].object + "\" in the scene"
                                    : "object \"" + moves[k].object + "\" is not movable"));
      r.status = PlanBuildStatus::BadAction;
      return r;
    }
    PlanStep st;
    st.kind = PlanStep::Kind::PickPlace;
    st.pick_place.object = moves[k].object;
    st.pick_place.pick = s.objects[idx].pose;
    st.pick_place.place = moves[k].place;
    r.plan.steps.push_back(st);
    s = apply_action(s, moves[k]);
  }
  if (cancel && cancel->cancelled()) {
    r.status = PlanBuildStatus::Cancelled;
    return r;
  }
  if (progress) progress(0.1, "planning circuits");
  // The circuits by the paper's rule (the same function the generators and the oracle use).
  const EpisodeOutcome ep = run_episode(scene, moves, options.planner, cancel);
  if (cancel && cancel->cancelled()) {
    r.status = PlanBuildStatus::Cancelled;
    return r;
  }
  r.circuits[0] = ep.circuits[0];
  r.circuits[1] = ep.circuits[1];
  r.total_reward = ep.total_reward;
  // With inverted electrodes run_episode drew A before the last action (unless A was drawn
  // already, then there is nothing to draw).
  const bool early_a = scene.electrodes.inverted && !moves.empty();
  bool any = false;
  for (int c = 0; c < 2; ++c) {
    const CircuitPlan& cp = r.circuits[c];
    const char* name = c == 0 ? "A" : "B";
    if (cp.drawn) {
      r.messages.push_back(std::string("circuit ") + name + ": already drawn in the scene");
      any = true;
      continue;
    }
    if (!cp.feasible) {
      r.messages.push_back(std::string("circuit ") + name + ": no path: " + cp.reason);
      continue;
    }
    PlanStep st;
    st.kind = PlanStep::Kind::Stroke;
    st.stroke.circuit = name;
    st.stroke.speed = options.draw_speed;
    st.stroke.flow = options.flow;
    st.stroke.points = cp.path;
    auto at = r.plan.steps.end();
    if (c == 0 && early_a) at = r.plan.steps.begin() + static_cast<long>(moves.size()) - 1;
    const int index = static_cast<int>(at - r.plan.steps.begin());
    r.plan.steps.insert(at, st);
    if (c == 1 && r.stroke_step[0] >= index) ++r.stroke_step[0];
    r.stroke_step[c] = index;
    any = true;
  }
  if (r.stroke_step[0] < 0 && r.stroke_step[1] < 0 && !any) r.status = PlanBuildStatus::NoCircuit;
  if (progress) progress(1.0, "done");
  return r;
}

double estimate_duration(const MachineProgram& program, const DurationModel& model) {
  double pos[3] = {0, 0, 0};
  bool known = false;  // the start position is unknown until the first full move
  double feed = 0;     // mm/min
  double t = 0;
  for (const ProgramLine& l : program.lines) {
    const std::string& s = l.text;
    if (s.empty() || s[0] == '(') continue;
    if (s.rfind("M3", 0) == 0 || s.rfind("M5", 0) == 0) {
      t += model.pump_switch_s;
      continue;
    }
    if (s.rfind("M10", 0) == 0) {
      t += model.gripper_s;
      continue;
    }
    const bool g0 = s.rfind("G0 ", 0) == 0, g1 = s.rfind("G1 ", 0) == 0;
    if (!g0 && !g1) continue;
    double to[3] = {pos[0], pos[1], pos[2]};
    bool moved[3] = {false, false, false};
    for (std::size_t i = 0; i < s.size(); ++i) {
      const char c = s[i];
      const int axis = c == 'X' ? 0 : c == 'Y' ? 1 : c == 'Z' ? 2 : -1;
      if (axis >= 0) {
        to[axis] = std::strtod(s.c_str() + i + 1, nullptr);
        moved[axis] = true;
      } else if (c == 'F') {
        feed = std::strtod(s.c_str() + i + 1, nullptr);
      }
    }
    const double d =
        std::sqrt((to[0] - pos[0]) * (to[0] - pos[0]) + (to[1] - pos[1]) * (to[1] - pos[1]) +
                  (to[2] - pos[2]) * (to[2] - pos[2])) /
        1000.0;
    if (known) {
      const double speed = g0 ? model.rapid_speed : feed / 60000.0;
      if (speed > 0) t += d / speed;
    }
    pos[0] = to[0], pos[1] = to[1], pos[2] = to[2];
    known = known || (moved[0] && moved[1]);
  }
  return t;
}

std::vector<MotionKey> plan_motion(const MachineProgram& program, const DurationModel& model) {
  std::vector<MotionKey> keys;
  MotionKey k;
  bool have_xy = false;
  double feed = 0;
  for (std::size_t li = 0; li < program.lines.size(); ++li) {
    const ProgramLine& l = program.lines[li];
    const std::string& s = l.text;
    if (s.empty() || s[0] == '(') continue;
    k.line = static_cast<long>(li);
    if (l.step != k.step) k.ink_points = 0;
    k.step = l.step;
    auto number_after = [&](char c, double* out) {
      const auto p = s.find(c);
      if (p == std::string::npos) return false;
      *out = std::strtod(s.c_str() + p + 1, nullptr);
      return true;
    };
    if (s.rfind("M3", 0) == 0 || s.rfind("M5", 0) == 0) {
      k.pumping = s[1] == '3';
      if (k.pumping) k.ink_points = 1;  // the stroke's first point, where the pen came down
      k.t += model.pump_switch_s;
      if (have_xy) keys.push_back(k);
      continue;
    }
    if (s.rfind("M100", 0) == 0) {
      double deg = 0;
      if (number_after('P', &deg)) k.yaw = deg * kPi / 180;
      k.t += model.gripper_s;
      if (have_xy) keys.push_back(k);
      continue;
    }
    if (s == "M101" || s == "M102") {
      k.closed = s == "M101";
      k.t += model.gripper_s;
      if (have_xy) keys.push_back(k);
      continue;
    }
    const bool g0 = s.rfind("G0 ", 0) == 0, g1 = s.rfind("G1 ", 0) == 0;
    if (!g0 && !g1) continue;
    double v = 0;
    Vec3 to = k.tool;
    bool x = false, y = false;
    if ((x = number_after('X', &v))) to.x = v / 1000;
    if ((y = number_after('Y', &v))) to.y = v / 1000;
    if (number_after('Z', &v)) to.z = v / 1000;
    if (number_after('F', &v)) feed = v;
    if (have_xy) {
      const double d =
          std::sqrt((to.x - k.tool.x) * (to.x - k.tool.x) + (to.y - k.tool.y) * (to.y - k.tool.y) +
                    (to.z - k.tool.z) * (to.z - k.tool.z));
      const double speed = g0 ? model.rapid_speed : feed / 60000.0;
      if (speed > 0) k.t += d / speed;
    }
    k.tool = to;
    if (k.pumping && g1 && (x || y)) ++k.ink_points;
    if (x && y) have_xy = true;
    if (have_xy) keys.push_back(k);
  }
  return keys;
}

PlanSummary summarize_plan(const DrawingPlan& plan, const ProgramOptions& po,
                           const DurationModel& model) {
  PlanSummary out;
  out.hash = plan_hash(plan);
  try {
    out.program = make_program(plan, po);
  } catch (const Error& e) {
    out.problems.push_back({e.field(), e.reason()});
  }
  for (const PlanIssue& is : validate_plan(plan, {}, po)) out.problems.push_back(is);
  out.seconds = estimate_duration(out.program, model);
  const InkParams& ink = plan.scene.ink;
  const RobotPlacement& rb = plan.scene.robot;
  double nearest_reach = 0;
  std::string nearest_field;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& st = plan.steps[i];
    StepSummary ss;
    ss.kind = st.kind;
    auto reach = [&](double x, double y, const std::string& f) {
      const double d = std::hypot(x - rb.base.x, y - rb.base.y);
      if (d > nearest_reach) nearest_reach = d, nearest_field = f;
    };
    const std::string f = "steps[" + std::to_string(i) + "]";
    if (st.kind == PlanStep::Kind::PickPlace) {
      ss.title = "pick " + st.pick_place.object + " at " + pose_text(st.pick_place.pick) +
                 ", place at " + pose_text(st.pick_place.place);
      reach(st.pick_place.pick.x, st.pick_place.pick.y, f + ".pick");
      reach(st.pick_place.place.x, st.pick_place.place.y, f + ".place");
    } else {
      ss.length = polyline_length(st.stroke.points);
      if (ink.width > 0) {
        ss.resistance = ink.sheet_resistance * ss.length / ink.width;
        ss.ink_volume = ss.length * ink.width * ink.wet_thickness;
      }
      ss.title = "stroke " + (st.stroke.circuit.empty() ? std::string("-") : st.stroke.circuit) +
                 fmt(": %.1f mm at %.1f mm/s, flow %.2f", ss.length * 1000, st.stroke.speed * 1000,
                     st.stroke.flow);
      out.ink_length += ss.length;
      out.ink_volume += ss.ink_volume;
      for (std::size_t k = 0; k < st.stroke.points.size(); ++k)
        reach(st.stroke.points[k].x, st.stroke.points[k].y,
              f + ".points[" + std::to_string(k) + "]");
    }
    MachineProgram part;
    for (std::size_t k = 0; k < out.program.lines.size(); ++k)
      if (out.program.lines[k].step == static_cast<int>(i)) {
        if (ss.first_line < 0) ss.first_line = static_cast<int>(k);
        ++ss.line_count;
        if (part.lines.empty() && k > 0) part.lines.push_back(out.program.lines[k - 1]);
        part.lines.push_back(out.program.lines[k]);
      }
    ss.seconds = estimate_duration(part, model);
    out.steps.push_back(ss);
  }
  if (rb.reach > 0 && nearest_reach > 0.95 * rb.reach && nearest_reach <= rb.reach)
    out.warnings.push_back(nearest_field + fmt(": near the reach limit (%.0f mm of %.0f mm)",
                                               nearest_reach * 1000, rb.reach * 1000));
  if (plan.travel_height < 0.02)
    out.warnings.push_back("travel_height: low clearance (" +
                           std::to_string(std::lround(plan.travel_height * 1000)) +
                           " mm above the highest point)");
  return out;
}

const char* to_string(ApprovalState s) {
  switch (s) {
    case ApprovalState::Unapproved:
      return "unapproved";
    case ApprovalState::Valid:
      return "valid";
    case ApprovalState::Stale:
      return "stale";
  }
  return "?";
}

ApprovalState approval_state(const DrawingPlan& plan) {
  if (plan.approval.hash.empty()) return ApprovalState::Unapproved;
  return plan.approval.hash == plan_hash(plan) ? ApprovalState::Valid : ApprovalState::Stale;
}

void approve_plan(DrawingPlan* plan, const std::string& by, const std::string& at) {
  std::string name = by;
  while (!name.empty() && name.back() == ' ') name.pop_back();
  while (!name.empty() && name.front() == ' ') name.erase(name.begin());
  if (name.empty()) throw Error("plan", "approval.by", "the operator's name is empty");
  if (name.size() > 100) throw Error("plan", "approval.by", "longer than 100 characters");
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw Error("plan", "approval.by", "contains a control character");
  plan->approval.by = name;
  plan->approval.at = at.empty() ? utc_now_iso8601() : at;
  plan->approval.hash = plan_hash(*plan);
}

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

}  // namespace ink
