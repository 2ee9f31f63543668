#include "core/program/gcode_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "core/program/plan_io.h"
#include "core/program/scene_replay.h"
#include "core/util/error.h"

namespace ink {
namespace {

std::string mm(double meters) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", meters * 1000.0);
  std::string s = b;
  if (s == "-0.000") s = "0.000";
  return s;
}

std::string feed(double mps) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", std::max(1.0, std::round(mps * 60000.0)));
  return b;
}

class Writer {
 public:
  Writer(const DrawingPlan& plan, const ProgramOptions& o)
      : plan_(plan), o_(o), scene_(plan.scene) {
    prog_.rig = o.rig;
    prog_.plan_hash = plan_hash(plan);
    double top = 0;
    for (const Object& ob : plan.scene.objects) top = std::max(top, ob.z + ob.size.z);
    for (const PlanStep& s : plan.steps)
      if (s.kind == PlanStep::Kind::Stroke)
        for (const Vec3& p : s.stroke.points) top = std::max(top, p.z);
    safe_z_ = top + plan.travel_height;
  }

  MachineProgram run() {
    arm("G21 G90", -1);
    if (o_.home_first) arm("$H", -1);
    pump("M5", -1);
    arm("G0 Z" + mm(safe_z_), -1);
    for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
      const PlanStep& s = plan_.steps[i];
      if (s.kind == PlanStep::Kind::PickPlace)
        pick_place(s.pick_place, static_cast<int>(i));
      else
        stroke(s.stroke, static_cast<int>(i));
    }
    arm("G0 Z" + mm(safe_z_), -1);
    return std::move(prog_);
  }

 private:
  void arm(const std::string& t, int step) { prog_.lines.push_back({Device::Arm, t, step}); }
  void pump(const std::string& t, int step) {
    prog_.lines.push_back({o_.rig == RigProfile::Grbl ? Device::Arm : Device::Pump, t, step});
  }
  void travel(double x, double y, int step) {
    arm("G0 Z" + mm(safe_z_), step);
    arm("G0 X" + mm(x) + " Y" + mm(y), step);
  }
  std::string yaw(double rad) const {
    double d = std::remainder(rad, 2 * M_PI) * 180.0 / M_PI;
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", d);
    return b;
  }

  void pick_place(const PickPlace& a, int step) {
    const std::string where = "steps[" + std::to_string(step) + "]";
    if (o_.rig == RigProfile::Grbl)
      throw Error("plan", where, "pick/place needs the arm bridge (stock GRBL has no gripper)");
    const int idx = scene_.find(a.object);
    if (idx < 0)
      throw Error("plan", where + ".object", "no object \"" + a.object + "\" in the scene");
    const Object& ob = scene_.scene().objects[idx];
    const double tip = grasp_tip_height(ob.size.z, o_.grasp);  // above what the object stands on
    const double pick_z = ob.z + tip;
    scene_.apply(a);  // the scene after this step
    const double place_z = scene_.scene().objects[idx].z + tip;
    const std::string slow = feed(plan_.approach_speed);
    arm("(step " + std::to_string(step) + " pick " + comment_safe(a.object.substr(0, 40)) + ")",
        step);
    travel(a.pick.x, a.pick.y, step);
    arm("M100 P" + yaw(a.pick.yaw), step);
    arm("M102", step);
    arm("G1 Z" + mm(pick_z) + " F" + slow, step);
    arm("M101", step);
    arm("G1 Z" + mm(safe_z_) + " F" + slow, step);
    arm("G0 X" + mm(a.place.x) + " Y" + mm(a.place.y), step);
    arm("M100 P" + yaw(a.place.yaw), step);
    arm("G1 Z" + mm(place_z) + " F" + slow, step);
    arm("M102", step);
    arm("G1 Z" + mm(safe_z_) + " F" + slow, step);
  }

  void stroke(const InkTrace& s, int step) {
    const Vec3& a = s.points.front();
    const Vec3& b = s.points.back();
    const std::string slow = feed(plan_.approach_speed);
    const long rate = std::lround(std::clamp(s.flow, 0.0, 1.0) * o_.max_pump_s);
    arm("(step " + std::to_string(step) + " stroke " + comment_safe(s.circuit.substr(0, 8)) + ")",
        step);
    travel(a.x, a.y, step);
    arm("G0 Z" + mm(a.z + plan_.travel_height), step);  // 5 cm above the start
    arm("G1 Z" + mm(a.z) + " F" + slow, step);          // descend
    pump("M3 S" + std::to_string(rate), step);          // pump on at the start
    const std::string f = " F" + feed(s.speed);
    for (std::size_t k = 1; k < s.points.size(); ++k) {
      const Vec3& p = s.points[k];
      arm("G1 X" + mm(p.x) + " Y" + mm(p.y) + " Z" + mm(p.z) + (k == 1 ? f : ""), step);
    }
    pump("M5", step);                                                 // pump off at the end
    arm("G1 Z" + mm(b.z + plan_.travel_height) + " F" + slow, step);  // lift
  }

  const DrawingPlan& plan_;
  ProgramOptions o_;
  SceneReplay scene_;  ///< the scene before the step being written
  MachineProgram prog_;
  double safe_z_ = 0.05;
};

}  // namespace

std::string grbl_line_problem(const std::string& line) {
  if (line.size() > static_cast<std::size_t>(kMaxLineLength))
    return "longer than " + std::to_string(kMaxLineLength) + " characters";
  bool comment = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", c);
    const std::string at = " at column " + std::to_string(i + 1);
    if (c >= 0x80)
      return std::string("byte ") + hex + at +
             " (GRBL takes bytes above 0x7F as real-time commands)";
    if (c < 0x20 || c == 0x7F) return std::string("control character ") + hex + at;
    if (c == '?' || c == '!' || c == '~')
      return std::string("real-time character '") + static_cast<char>(c) + "'" + at;
    if (c == ';') return "';'" + at + " (comment to the end of the line)";
    if (c == '(') {
      if (comment) return "nested '('" + at + " (GRBL ends a comment at the first ')')";
      comment = true;
    } else if (c == ')') {
      if (!comment) return "')' outside a comment" + at;
      comment = false;
    }
  }
  if (comment) return "comment not closed";
  return "";
}

std::string comment_safe(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    std::string_view(" _.,:+#=/-").find(c) != std::string_view::npos;
    if (!ok) c = '_';
  }
  return s;
}

MachineProgram make_program(const DrawingPlan& plan, const ProgramOptions& options) {
  return Writer(plan, options).run();
}

}  // namespace ink
