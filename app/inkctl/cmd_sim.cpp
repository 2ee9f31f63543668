// inkctl sim: runs pick-and-place actions (or the scene's oracle) in the Bullet simulation and
// writes every observation (heightmap, colormap, camera images) and the final scene.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/inkctl/commands.h"
#include "core/perception/heightmap_io.h"
#include "core/perception/rgbd_capture.h"
#include "core/planning/path_search.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "core/sim/heightmap_image.h"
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

}  // namespace

int cmd_sim(int argc, char** argv) {
  bool help = false;
  for (int i = 1; i < argc; ++i)
    help |= !std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h");
  if (help || argc < 2) {
    std::fprintf(
        help ? stdout : stderr,
        "usage: inkctl sim --scene FILE --out DIR [--actions FILE] [--seed N]\n"
        "                  [--planner paper|anyangle|reference] [--noise] [--with-arm]\n"
        "                  [--grasp constraint|contact] [--calibration-error X,Y,Z]\n"
        "                  [--z-uncertainty MM]\n"
        "Runs the actions (default: the scene's task.oracle) in the Bullet simulation of\n"
        "the rig and writes DIR/step_NN/ for the initial observation (00) and after each\n"
        "action, all pictures drawn +y up:\n"
        "  heightmap.png      heights colour-mapped 0..60 mm (plan --png ramp), scale bar\n"
        "  heightmap_raw.png  16-bit grey heights in 0.1 mm units (for tools)\n"
        "  colormap.png       fused colours\n"
        "  cameras/NAME_{color,depth}.png + NAME.json (depth 16-bit, 0.1 mm units)\n"
        "and DIR/final_scene.json, DIR/summary.json.\n"
        "  --actions  {\"actions\": [{\"pick\": {\"x\":..,\"y\":..,\"yaw\":..}, "
        "\"place\": {...}}]}\n"
        "  --noise    D415-like depth noise (seeded by --seed, default 0)\n"
        "  --with-arm pictures draw the arm, and DIR/step_NN/grasp/ shows the moment the\n"
        "             fingers close (the primitives still decide without the arm)\n"
        "  --grasp    constraint (default, the paper's fixed grasp constraint) or contact\n"
        "             (motor-driven fingers hold by friction and can slip, e.g. off a\n"
        "             prism's slopes; see docs/simulation.md)\n"
        "  --calibration-error X,Y,Z  mm added to every position the arm is sent to (a\n"
        "             mis-calibrated rig; the robot does not know it)\n"
        "  --z-uncertainty MM  how far the rig's z may be off: low objects (e.g. the 12 mm\n"
        "             ramps) are picked from high to low, going down after each close on\n"
        "             nothing (default 0: one open-loop height)\n"
        "exit: 0 all primitives ok, 1 a primitive failed, 2 usage, 3 bad input file\n");
    return help ? kOk : kUsage;
  }
  std::string scene_file, actions_file, out;
  std::uint64_t seed = 0;
  ink::EnvironmentOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "inkctl sim: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
    if (a == "--scene" && (v = need("--scene"))) {
      scene_file = v;
    } else if (a == "--actions" && (v = need("--actions"))) {
      actions_file = v;
    } else if (a == "--out" && (v = need("--out"))) {
      out = v;
    } else if (a == "--seed" && (v = need("--seed"))) {
      char* end = nullptr;
      errno = 0;
      seed = std::strtoull(v, &end, 10);
      if (errno || !end || *end || *v == '-')
        return std::fprintf(stderr, "inkctl sim: --seed: not a number: %s\n", v), kUsage;
    } else if (a == "--planner" && (v = need("--planner"))) {
      if (!ink::parse_planner(v, &opt.planner))
        return std::fprintf(stderr,
                            "inkctl sim: --planner: expected paper, anyangle or reference\n"),
               kUsage;
    } else if (a == "--noise") {
      opt.depth_noise = {0.0002, 0.0008};
    } else if (a == "--grasp" && (v = need("--grasp"))) {
      if (!ink::parse_grasp_mode(v, &opt.grasp))
        return std::fprintf(stderr, "inkctl sim: --grasp: expected constraint or contact\n"),
               kUsage;
    } else if (a == "--with-arm") {
      opt.observe_with_arm = true;
    } else if (a == "--calibration-error" && (v = need("--calibration-error"))) {
      double x = 0, y = 0, z = 0;
      char tail = 0;
      if (std::sscanf(v, "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3 || !std::isfinite(x) ||
          !std::isfinite(y) || !std::isfinite(z) || std::abs(x) > 50 || std::abs(y) > 50 ||
          std::abs(z) > 50)
        return std::fprintf(stderr,
                            "inkctl sim: --calibration-error: expected X,Y,Z in mm, each within "
                            "+/-50: %s\n",
                            v),
               kUsage;
      opt.pick_place.calibration_error = Eigen::Vector3d(x, y, z) * 1e-3;
    } else if (a == "--z-uncertainty" && (v = need("--z-uncertainty"))) {
      char* end = nullptr;
      const double mm = std::strtod(v, &end);
      if (!end || *end || !(mm >= 0 && mm <= 20))
        return std::fprintf(stderr, "inkctl sim: --z-uncertainty: expected 0..20 (mm): %s\n", v),
               kUsage;
      opt.pick_place.z_uncertainty = mm * 1e-3;
    } else {
      if (!v) std::fprintf(stderr, "inkctl sim: unexpected argument %s (see --help)\n", argv[i]);
      return kUsage;
    }
  }
  if (scene_file.empty() || out.empty())
    return std::fprintf(stderr, "inkctl sim: --scene and --out are required\n"), kUsage;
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

}  // namespace inkctl
