// inkctl sim: runs pick-and-place actions (or the scene's oracle) in the Bullet simulation and
// writes every observation (heightmap, colormap, camera images) and the final scene.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/inkctl/commands.h"
#include "core/perception/heightmap_io.h"
#include "core/perception/rgbd_capture.h"
#include "core/planning/path_search.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "core/sim/heightmap_picture.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/png.h"

namespace inkctl {
namespace {

/// Writes heightmap.png (colour-mapped with a scale), heightmap_raw.png (16-bit, 0.1 mm),
/// colormap.png (all +y up) and the camera capture of an observation.
void write_observation(const std::string& dir, const ink::Observation& o,
                       const std::vector<ink::Camera>& cams) {
  std::filesystem::create_directories(dir);
  const ink::FusedHeightmap& m = o.heightmap;
  std::vector<std::uint8_t> colour(static_cast<std::size_t>(m.cols) * m.rows * 3);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const std::size_t src = static_cast<std::size_t>(r) * m.cols + c;
      const std::size_t dst = static_cast<std::size_t>(m.rows - 1 - r) * m.cols + c;
      for (int k = 0; k < 3; ++k) colour[3 * dst + k] = m.rgb[3 * src + k];
    }
  ink::write_heightmap_png(dir + "/heightmap.png", m);
  ink::save_height_png16(dir + "/heightmap_raw.png", m);
  ink::write_png_rgb8(dir + "/colormap.png", m.cols, m.rows, colour);
  ink::save_capture(dir + "/cameras", ink::RgbdCapture{cams, o.images});
}

/// "X,Y,Z" in mm, each within +/-50; false for anything else.
bool parse_offset(const std::string& v, Eigen::Vector3d* mm) {
  double x = 0, y = 0, z = 0;
  char tail = 0;
  if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3 || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(z) || std::abs(x) > 50 || std::abs(y) > 50 ||
      std::abs(z) > 50)
    return false;
  *mm = Eigen::Vector3d(x, y, z);
  return true;
}

struct SimOptions {
  std::string scene_file, actions_file, out, calibration_error;
  std::uint64_t seed = 0;
  bool noise = false, with_arm = false;
  double z_uncertainty_mm = 0;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  ink::GraspMode grasp = ink::GraspMode::Constraint;
};

int sim(const SimOptions& so) {
  const std::string& scene_file = so.scene_file;
  const std::string& actions_file = so.actions_file;
  const std::string& out = so.out;
  const std::uint64_t seed = so.seed;
  ink::EnvironmentOptions opt;
  opt.planner = so.planner;
  opt.grasp = so.grasp;
  if (so.noise) opt.depth_noise = {0.0002, 0.0008};
  opt.observe_with_arm = so.with_arm;
  Eigen::Vector3d mm = Eigen::Vector3d::Zero();
  if (!so.calibration_error.empty()) parse_offset(so.calibration_error, &mm);
  opt.pick_place.calibration_error = mm * 1e-3;
  opt.pick_place.z_uncertainty = so.z_uncertainty_mm * 1e-3;
  ink::Scene scene;
  std::vector<ink::Action> actions;
  try {
    scene = ink::load_scene(scene_file);
    if (!actions_file.empty()) actions = ink::load_actions(actions_file);
  } catch (const ink::SceneError& e) {
    for (const auto& is : e.issues())
      std::fprintf(stderr, "%s:%s: %s\n", scene_file.c_str(), is.field.c_str(), is.reason.c_str());
    return kInputError;
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  }
  if (actions_file.empty() && scene.task.oracle.empty())
    return std::fprintf(stderr, "%s:task.oracle: no --actions given and the scene has no oracle\n",
                        scene_file.c_str()),
           kInputError;
  try {
    ink::Environment env(opt);
    ink::Observation obs = env.reset(scene, seed);
    const auto cams = ink::default_rig_cameras();
    char name[32];
    write_observation(out + "/step_00", obs, cams);
    nlohmann::json summary = nlohmann::json::object();
    summary["steps"] = nlohmann::json::array();
    auto drawn_json = [](const ink::CircuitPlan& c) {
      std::printf("  circuit %s drawn: %s, length %.4f m, reward %.4f\n", ink::to_string(c.circuit),
                  c.feasible ? "feasible" : "infeasible", c.length, c.reward);
      return nlohmann::json{{"circuit", ink::to_string(c.circuit)},
                            {"feasible", c.feasible},
                            {"length", c.length},
                            {"reward", c.reward}};
    };
    // Inverted electrodes in a one-step episode: circuit A before the first observation.
    if (!env.drawn_at_reset().empty()) {
      std::printf("reset:\n");
      for (const auto& c : env.drawn_at_reset()) summary["drawn_at_reset"].push_back(drawn_json(c));
    }
    bool all_ok = true;
    double reward = 0;
    for (int k = 0; k < env.episode_steps(); ++k) {
      ink::Action a;
      if (actions_file.empty()) {
        if (!env.oracle_action(&a)) break;
      } else {
        if (k >= static_cast<int>(actions.size())) break;
        a = actions[k];
      }
      const ink::StepResult r = env.step(a);
      std::snprintf(name, sizeof name, "/step_%02d", k + 1);
      write_observation(out + name, r.observation, cams);
      if (!r.info.grasp_observation.images.empty())
        write_observation(out + name + "/grasp", r.info.grasp_observation, cams);
      all_ok &= r.info.pick == ink::PrimitiveStatus::Ok && r.info.place == ink::PrimitiveStatus::Ok;
      std::printf("step %d: pick (%.3f, %.3f, %.2f) %s, place (%.3f, %.3f, %.2f) %s\n", k + 1,
                  a.pick.x, a.pick.y, a.pick.yaw, ink::to_string(r.info.pick), a.place.x, a.place.y,
                  a.place.yaw, ink::to_string(r.info.place));
      nlohmann::json js;
      js["pick"] = ink::to_string(r.info.pick);
      js["place"] = ink::to_string(r.info.place);
      for (const auto& c : r.info.drawn) js["drawn"].push_back(drawn_json(c));
      summary["steps"].push_back(js);
      if (r.done) reward = r.reward;
    }
    summary["reward"] = reward;
    summary["urdf"] = opt.urdf.empty() ? ink::Environment::default_urdf() : opt.urdf;
    summary["steps_taken"] = env.steps_taken();
    summary["episode_steps"] = env.episode_steps();
    std::printf("reward %.4f after %d of %d steps\n", reward, env.steps_taken(),
                env.episode_steps());
    ink::save_scene(env.scene(), out + "/final_scene.json");
    ink::write_file_atomic(out + "/summary.json", summary.dump(2) + "\n");
    return all_ok && env.steps_taken() == env.episode_steps() ? kOk : kFailed;
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inkctl sim: %s\n", e.what());
    return kFailed;
  }
}

}  // namespace

Command add_sim(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* c = add_command(
      app, "sim", "run pick-and-place actions in simulation, write observations",
      "Runs the actions (default: the scene's task.oracle) in the Bullet simulation of\n"
      "the rig and writes DIR/step_NN/ for the initial observation (00) and after each\n"
      "action, all pictures drawn +y up:\n"
      "  heightmap.png      heights colour-mapped 0..60 mm (plan --png ramp), scale bar\n"
      "  heightmap_raw.png  16-bit grey heights in 0.1 mm units (for tools)\n"
      "  colormap.png       fused colours\n"
      "  cameras/NAME_{color,depth}.png + NAME.json (depth 16-bit, 0.1 mm units)\n"
      "and DIR/final_scene.json, DIR/summary.json.\n"
      "exit: 0 all primitives ok, 1 a primitive failed, 2 usage, 3 bad input file");
  c->add_option("--scene", o->scene_file, "scene file")->type_name("FILE")->required();
  c->add_option("--out", o->out, "output folder")->type_name("DIR")->required();
  c->add_option("--actions", o->actions_file,
                "{\"actions\": [{\"pick\": {\"x\":..,\"y\":..,\"yaw\":..}, \"place\": {...}}]}")
      ->type_name("FILE");
  add_seed(c, &o->seed, "seed of the depth noise (default 0)");
  add_planner(c, &o->planner);
  c->add_flag("--noise", o->noise, "D415-like depth noise (seeded by --seed)");
  c->add_flag("--with-arm", o->with_arm,
              "pictures draw the arm, and DIR/step_NN/grasp/ shows the moment the fingers close "
              "(the primitives still decide without the arm)");
  add_enum(c, "--grasp", &o->grasp, {ink::GraspMode::Constraint, ink::GraspMode::Contact},
           "constraint (default, the paper's fixed grasp constraint) or contact (motor-driven "
           "fingers hold by friction and can slip, e.g. off a prism's slopes; see "
           "docs/simulation.md)");
  c->add_option("--calibration-error", o->calibration_error,
                "mm added to every position the arm is sent to (a mis-calibrated rig; the "
                "robot does not know it)")
      ->type_name("X,Y,Z")
      ->check(CLI::Validator(
          [](std::string& v) {
            Eigen::Vector3d mm;
            return parse_offset(v, &mm) ? std::string()
                                        : "expected X,Y,Z in mm, each within +/-50: " + v;
          },
          ""));
  c->add_option("--z-uncertainty", o->z_uncertainty_mm,
                "how far the rig's z may be off: low objects (e.g. the 12 mm ramps) are "
                "picked from high to low, going down after each close on nothing (default 0: "
                "one open-loop height)")
      ->type_name("MM")
      ->check(real("0..20 (mm)", [](double mm) { return mm >= 0 && mm <= 20; }));
  return {c, [o] { return sim(*o); }};
}

}  // namespace inkctl
