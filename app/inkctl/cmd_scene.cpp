// inkctl validate | generate | plan: the headless scene -> terrain -> ink path -> reward spine.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/inkctl/commands.h"
#include "core/perception/heightmap_fusion.h"
#include "core/perception/rgbd_capture.h"
#include "core/planning/circuit_planner.h"
#include "core/planning/diagnosis.h"
#include "core/planning/episode.h"
#include "core/planning/plan_image.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"

namespace inkctl {

namespace {

/// Prints the warnings among `issues` (none with -q), one line each with control characters
/// escaped.
void print_warnings(const std::string& file, const std::vector<ink::SceneIssue>& issues) {
  if (quiet()) return;
  for (const auto& i : issues)
    if (i.severity == ink::SceneIssue::Severity::Warning)
      std::fprintf(stderr, "%s\n",
                   ink::Error::compose(file, i.field, "warning: " + i.reason).c_str());
}

/// Prints a load failure: the errors (one line each, capped with a count), then the warnings.
void print_failure(const std::string& file, const ink::SceneError& e) {
  std::fprintf(stderr, "%s\n", e.what());
  print_warnings(file, e.issues());
}

struct ValidateOptions {
  std::vector<std::string> files;
  bool json = false;
};

nlohmann::ordered_json issues_json(const std::vector<ink::SceneIssue>& issues,
                                   ink::SceneIssue::Severity severity) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& i : issues)
    if (i.severity == severity) j.push_back({{"field", i.field}, {"reason", i.reason}});
  return j;
}

int validate(const ValidateOptions& o) {
  int rc = kOk;
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const std::string& file : o.files) {
    std::vector<ink::SceneIssue> warnings;
    nlohmann::ordered_json j;
    j["file"] = file;
    try {
      const ink::Scene s = ink::load_scene(file, &warnings);
      print_warnings(file, warnings);
      if (!o.json)
        std::printf("%s: ok (%zu objects, %zu forbidden zones, %s electrodes, %d steps)\n",
                    file.c_str(), s.objects.size(), s.zones.size(),
                    s.electrodes.inverted ? "inverted" : "normal", s.episode_steps());
      j["valid"] = true;
      j["objects"] = s.objects.size();
      j["zones"] = s.zones.size();
      j["electrodes"] = s.electrodes.inverted ? "inverted" : "normal";
      j["steps"] = s.episode_steps();
      j["errors"] = nlohmann::ordered_json::array();
      j["warnings"] = issues_json(warnings, ink::SceneIssue::Severity::Warning);
    } catch (const ink::SceneError& e) {
      print_failure(file, e);
      const bool unreadable = e.issues().size() == 1 && e.issues()[0].field.empty() &&
                              !std::filesystem::is_regular_file(file);
      rc = std::max(rc, unreadable ? int(kInputError) : int(kFailed));
      j["valid"] = false;
      j["unreadable"] = unreadable;
      j["errors"] = issues_json(e.issues(), ink::SceneIssue::Severity::Error);
      j["warnings"] = issues_json(e.issues(), ink::SceneIssue::Severity::Warning);
    }
    files.push_back(j);
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["valid"] = rc == kOk;
    j["files"] = files;
    std::cout << j.dump(2) << "\n";
  }
  return rc;
}

}  // namespace

Command add_validate(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* c = add_command(
      app, "validate", "check scene files, print every error as file:field: reason",
      "Checks scene files; prints each problem as file:json.path: reason on stderr.\n"
      "--json: one JSON document on stdout instead of the ok lines: {\"valid\", \"files\": "
      "[{\"file\",\n"
      "\"valid\", \"errors\" and \"warnings\" ([{\"field\", \"reason\"}]), an invalid file's\n"
      "\"unreadable\", a valid one's \"objects\", \"zones\", \"electrodes\", \"steps\"}]}.\n"
      "exit: 0 all valid, 1 some file invalid, 3 some file unreadable");
  c->add_option("FILE", o->files, "scene files")->required();
  c->add_flag("--json", o->json, "machine-readable result on stdout");
  return {c, [o] { return validate(*o); }};
}

namespace {

double episode_total(const ink::Scene& s, const std::vector<ink::OracleAction>& actions,
                     ink::PlannerKind planner) {
  return ink::run_episode(s, actions, planner).total_reward;
}

struct GenerateOptions {
  std::string task, out;
  std::uint64_t seed = 0, count = 1;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  bool json = false;
};

int generate(const GenerateOptions& o) {
  const std::vector<std::string> tasks =
      o.task == "all" ? ink::paper_task_names() : std::vector<std::string>{o.task};
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec)
    return std::fprintf(stderr, "%s: cannot create directory: %s\n", o.out.c_str(),
                        ec.message().c_str()),
           kInputError;
  const ink::PlannerKind planner = o.planner;
  auto scorer = [planner](const ink::Scene& s, const std::vector<ink::OracleAction>& a) {
    return episode_total(s, a, planner);
  };
  int rc = kOk;
  nlohmann::ordered_json scenes = nlohmann::ordered_json::array();
  for (const auto& t : tasks)
    for (std::uint64_t k = 0; k < o.count; ++k) {
      const std::uint64_t sd = o.seed + k;
      const std::string path = o.out + "/" + t + "-" + std::to_string(sd) + ".json";
      nlohmann::ordered_json j = {{"file", path}, {"task", t}, {"seed", sd}};
      try {
        const ink::GeneratedTask g = ink::generate_task(t, sd, scorer);
        ink::save_scene(g.scene, path);
        if (!o.json)
          std::printf("%s: reward before %.3f, after oracle %.3f (%d steps, %d attempts)\n",
                      path.c_str(), g.reward_before, g.reward_after, g.scene.episode_steps(),
                      g.attempts);
        j["reward_before"] = g.reward_before;
        j["reward_after"] = g.reward_after;
        j["steps"] = g.scene.episode_steps();
        j["attempts"] = g.attempts;
      } catch (const ink::Error& e) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
        j["error"] = e.what();
        rc = kFailed;
      }
      scenes.push_back(j);
    }
  if (o.json) {
    nlohmann::ordered_json j;
    j["planner"] = ink::to_string(o.planner);
    j["scenes"] = scenes;
    std::cout << j.dump(2) << "\n";
  }
  return rc;
}

}  // namespace

Command add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* c = add_command(
      app, "generate", "generate seeded scenes of a paper task",
      "Writes N seeded scenes of task T (seeds S..S+N-1) to DIR/T-<seed>.json, each with its\n"
      "expert solution (task.oracle), and prints the total reward before and after it.\n"
      "--json: one JSON document on stdout instead: {\"planner\", \"scenes\": [{\"file\", "
      "\"task\",\n"
      "\"seed\", \"reward_before\", \"reward_after\", \"steps\", \"attempts\"} or {..., "
      "\"error\"}]}.\n"
      "exit: 0 ok, 1 some seed had no solvable layout, 2 usage, 3 cannot write");
  add_task(c, &o->task, "one of the seven paper tasks, or all", {"all"})->required();
  add_seed(c, &o->seed, "first seed")->required();
  c->add_option("--count", o->count, "scenes per task (default 1)")
      ->type_name("N")
      ->check(whole(1, 100000));
  c->add_option("--out", o->out, "output folder")->type_name("DIR")->required();
  add_planner(c, &o->planner)->description("planner used to score (default anyangle)");
  c->add_flag("--json", o->json, "machine-readable result on stdout");
  return {c, [o] { return generate(*o); }};
}

namespace {

nlohmann::ordered_json diagnosis_json(const ink::CircuitDiagnosis& d) {
  nlohmann::ordered_json j;
  if (!d.feasible) {
    j["blocked_by"] = nlohmann::ordered_json::array();
    for (const auto& b : d.blocked_by) {
      static const char* kinds[] = {"object", "zone", "ink", "electrode", "table_edge"};
      j["blocked_by"].push_back(
          {{"kind", kinds[static_cast<int>(b.kind)]}, {"id", b.id}, {"text", b.text()}});
    }
    if (d.has_cut) j["cut"] = {{"x", d.cut.x}, {"y", d.cut.y}};
    j["no_single_move"] = d.no_single_move;
  }
  j["suggestions"] = nlohmann::ordered_json::array();
  for (const auto& s : d.suggestions) {
    static const char* kinds[] = {"remove_object", "ramp_over_zone", "ramp_over_ink"};
    j["suggestions"].push_back({{"kind", kinds[static_cast<int>(s.kind)]},
                                {"target", s.target},
                                {"object", s.object},
                                {"pose", {{"x", s.pose.x}, {"y", s.pose.y}, {"yaw", s.pose.yaw}}},
                                {"taken_away", s.taken_away},
                                {"reward_before", s.reward_before},
                                {"reward_after", s.reward_after},
                                {"feasible_after", s.feasible_after},
                                {"text", s.text()}});
  }
  return j;
}

nlohmann::ordered_json circuit_json(const ink::CircuitPlan& c) {
  nlohmann::ordered_json j;
  j["circuit"] = ink::to_string(c.circuit);
  j["feasible"] = c.feasible;
  j["drawn"] = c.drawn;
  if (!c.feasible) j["reason"] = c.reason;
  j["length_m"] = c.length;
  j["mincost_m"] = c.mincost;
  j["reward"] = c.reward;
  j["resistance_ohm"] = c.resistance;
  j["ink_volume_ml"] = c.ink_volume * 1e6;
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (const auto& p : c.path) pts.push_back({p.x, p.y, p.z});
  j["path"] = pts;
  return j;
}

struct PlanOptions {
  std::string file, png, capture;
  bool json = false, oracle = false, require_feasible = false;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
};

int plan(const PlanOptions& o) {
  const std::string& file = o.file;
  const ink::PlannerKind planner = o.planner;
  const bool oracle = o.oracle;
  ink::Scene scene;
  std::vector<ink::SceneIssue> warnings;
  try {
    scene = ink::load_scene(file, &warnings);
  } catch (const ink::SceneError& e) {
    print_failure(file, e);
    return kInputError;
  }
  print_warnings(file, warnings);
  const auto t0 = std::chrono::steady_clock::now();
  ink::ScenePlan plan;
  ink::Scene shown = scene;
  if (oracle) {
    if (scene.task.oracle.empty())
      return std::fprintf(stderr, "%s:task.oracle: the scene has no oracle\n", file.c_str()),
             kInputError;
    const ink::EpisodeOutcome ep = ink::run_episode(scene, scene.task.oracle, planner);
    plan.planner = planner;
    plan.circuits[0] = ep.circuits[0];
    plan.circuits[1] = ep.circuits[1];
    plan.total_reward = ep.total_reward;
    shown = ep.final_scene;
    shown.strokes = scene.strokes;  // picture: the rearranged objects, paths drawn on top
  } else if (!o.capture.empty()) {
    // The scene's electrodes, zones and ink on the surface a camera measured.
    ink::FusedHeightmap seen;
    try {
      const ink::RgbdCapture cap = ink::load_capture(o.capture);
      seen = ink::HeightmapFusion(cap.cameras, scene.workspace).fuse(cap.images);
    } catch (const ink::Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kInputError;
    }
    const float level = static_cast<float>(ink::table_level(seen));
    for (float& h : seen.height) h -= level;
    plan = ink::plan_scene(
        scene, ink::measured_terrain(scene, seen.height, seen.cols, seen.rows, seen.resolution),
        planner);
  } else {
    plan = ink::plan_scene(scene, planner);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!o.png.empty()) {
    try {
      ink::write_plan_png(o.png, shown, &plan, 2);
    } catch (const ink::Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kInputError;
    }
  }
  const auto d0 = std::chrono::steady_clock::now();
  // The diagnosis re-plans moves on the scene's geometry, which a capture does not describe.
  std::array<ink::CircuitDiagnosis, 2> why;
  for (int k = 0; k < 2; ++k) why[k].feasible = true;
  if (o.capture.empty()) why = ink::diagnose_scene(shown, plan, planner);
  const double diag_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - d0).count();
  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = file;
    j["planner"] = ink::to_string(planner);
    j["oracle"] = oracle;
    if (!o.capture.empty()) j["capture"] = o.capture;
    j["circuits"] = nlohmann::ordered_json::array();
    for (int k = 0; k < 2; ++k) {
      nlohmann::ordered_json cj = circuit_json(plan.circuits[k]);
      const nlohmann::ordered_json dj = diagnosis_json(why[k]);
      for (auto it = dj.begin(); it != dj.end(); ++it) cj[it.key()] = it.value();
      j["circuits"].push_back(cj);
    }
    j["diagnosis_ms"] = diag_ms;
    j["total_reward"] = plan.total_reward;
    j["time_ms"] = ms;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("scene %s  planner %s%s%s  (%.1f ms)\n", file.c_str(), ink::to_string(planner),
                oracle ? "  after oracle" : "",
                o.capture.empty() ? "" : ("  on capture " + o.capture).c_str(), ms);
    for (const auto& c : plan.circuits) {
      if (c.feasible)
        std::printf(
            "  circuit %s: %s  length %.1f mm (direct %.1f mm)  reward %.3f  %.1f ohm  %.3f ml "
            "ink\n",
            ink::to_string(c.circuit), c.drawn ? "drawn   " : "feasible", c.length * 1e3,
            c.mincost * 1e3, c.reward, c.resistance, c.ink_volume * 1e6);
      else
        std::printf("  circuit %s: infeasible  reward 0.000  (%s)\n", ink::to_string(c.circuit),
                    c.reason.c_str());
      const ink::CircuitDiagnosis& d = why[static_cast<int>(c.circuit)];
      if (!d.feasible) {
        std::string items;
        for (const auto& b : d.blocked_by) items += (items.empty() ? "" : ", ") + b.text();
        std::printf("    cut by %s", items.c_str());
        if (d.has_cut) std::printf(" at (%.0f, %.0f) mm", d.cut.x * 1e3, d.cut.y * 1e3);
        std::printf("\n");
        if (d.no_single_move) std::printf("    no single move makes it feasible\n");
      }
      for (const auto& s : d.suggestions)
        std::printf(
            "    %s %s: reward %.2f -> %.2f\n", s.text().c_str(),
            !d.feasible
                ? (std::string("would make ") + ink::to_string(c.circuit) + " feasible").c_str()
                : "would shorten it",
            s.reward_before, s.reward_after);
    }
    std::printf("  total reward %.3f  (weights %.2f / %.2f, mu %.2f)\n", plan.total_reward,
                scene.reward.weight_a, scene.reward.weight_b, scene.reward.mu);
    if (!oracle && o.capture.empty() && !scene.task.oracle.empty())
      std::printf(
          "  the scene has an expert rearrangement (%zu steps): add --oracle to plan after it\n",
          scene.task.oracle.size());
  }
  const bool feasible = plan.circuits[0].feasible && plan.circuits[1].feasible;
  return feasible || !o.require_feasible ? kOk : kFailed;
}

}  // namespace

Command add_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* c = add_command(
      app, "plan", "plan both ink circuits of a scene and score them",
      "Plans circuit A (robot+ to power+), paints it as ink, then plans B, and prints per\n"
      "circuit: feasibility, length, direct length, paper reward, resistance, ink volume.\n"
      "For a circuit that cannot be drawn: what cuts its electrodes apart (objects, zones,\n"
      "the other circuit's ink) and where the cut is narrowest; for it and for a circuit\n"
      "that makes a detour: the single moves that would fix it (remove an object to the\n"
      "waste zone, a ramp across a zone or an ink line), each checked by re-planning, with\n"
      "the total reward before and after (--json: blocked_by, cut, suggestions).\n"
      "With --capture DIR: the circuits on the surface a camera measured (the capture fused on\n"
      "the scene's workspace, its table level taken off; walls and covers from the measured\n"
      "heights, the scene's electrodes, zones and ink), without the diagnosis.\n"
      "exit: 0 planned (an infeasible circuit is a result, shown with its reason), 1 a circuit\n"
      "      is infeasible and --require-feasible was given, 2 usage, 3 bad scene");
  c->add_option("FILE", o->file, "scene file")->required();
  add_planner(c, &o->planner);
  c->add_flag("--oracle", o->oracle,
              "first run the scene's task.oracle actions by the paper's episode rule");
  c->add_flag("--json", o->json, "machine-readable output on stdout");
  c->add_option("--png", o->png, "picture: heightmap colour-mapped, labels, A red, B blue")
      ->type_name("OUT.png");
  c->add_flag("--require-feasible", o->require_feasible, "exit 1 when a circuit is infeasible");
  CLI::Option* capture =
      c->add_option("--capture", o->capture,
                    "plan on the surface a camera measured: a capture folder (frames, "
                    "intrinsics, pose; docs/simulation.md), fused on the scene's workspace; the "
                    "scene gives the electrodes, zones and ink")
          ->type_name("DIR");
  capture->excludes(c->get_option("--oracle"));
  capture->excludes(c->get_option("--png"));
  return {c, [o] { return plan(*o); }};
}

}  // namespace inkctl
