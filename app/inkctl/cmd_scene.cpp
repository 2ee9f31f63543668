// inkctl validate | generate | plan: the headless scene -> terrain -> ink path -> reward spine.
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/inkctl/cli_args.h"
#include "app/inkctl/commands.h"
#include "core/planning/circuit_planner.h"
#include "core/planning/diagnosis.h"
#include "core/planning/episode.h"
#include "core/planning/plan_image.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"

namespace inkctl {

namespace {

/// Value of option argv[i] (advances i); prints an error when missing.
const char* value(int argc, char** argv, int& i) {
  if (i + 1 >= argc) {
    std::fprintf(stderr, "inkctl: option %s needs a value\n", argv[i]);
    return nullptr;
  }
  return argv[++i];
}

bool parse_u64(const char* s, std::uint64_t* out) {
  char* end = nullptr;
  errno = 0;
  unsigned long long v = std::strtoull(s, &end, 10);
  if (errno || !end || *end || *s == '-') return false;
  *out = v;
  return true;
}

/// Prints the warnings among `issues`, one line each with control characters escaped.
void print_warnings(const std::string& file, const std::vector<ink::SceneIssue>& issues) {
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

}  // namespace

int cmd_validate(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl validate FILE...\n"
                 "Checks scene files; prints each problem as file:json.path: reason on stderr.\n"
                 "exit: 0 all valid, 1 some file invalid, 3 some file unreadable\n");
    return argc < 2 ? kUsage : kOk;
  }
  int rc = kOk;
  for (int i = 1; i < argc; ++i) {
    std::vector<ink::SceneIssue> warnings;
    try {
      const ink::Scene s = ink::load_scene(argv[i], &warnings);
      print_warnings(argv[i], warnings);
      std::printf("%s: ok (%zu objects, %zu forbidden zones, %s electrodes, %d steps)\n", argv[i],
                  s.objects.size(), s.zones.size(), s.electrodes.inverted ? "inverted" : "normal",
                  s.episode_steps());
    } catch (const ink::SceneError& e) {
      print_failure(argv[i], e);
      const bool unreadable = e.issues().size() == 1 && e.issues()[0].field.empty() &&
                              !std::filesystem::is_regular_file(argv[i]);
      rc = std::max(rc, unreadable ? int(kInputError) : int(kFailed));
    }
  }
  return rc;
}

namespace {

double episode_total(const ink::Scene& s, const std::vector<ink::OracleAction>& actions,
                     ink::PlannerKind planner) {
  return ink::run_episode(s, actions, planner).total_reward;
}

}  // namespace

int cmd_generate(int argc, char** argv) {
  if (wants_help(argc, argv)) {
    std::printf(
        "usage: inkctl generate --task T --seed S [--count N] --out DIR [--planner P]\n"
        "Writes N seeded scenes of task T (seeds S..S+N-1) to DIR/T-<seed>.json, each with its\n"
        "expert solution (task.oracle), and prints the total reward before and after it.\n"
        "T: one of the seven paper tasks, or 'all'. P: planner used to score (default anyangle).\n"
        "exit: 0 ok, 1 some seed had no solvable layout, 2 usage, 3 cannot write\n");
    return kOk;
  }
  std::string task, out;
  std::uint64_t seed = 0, count = 1;
  bool have_seed = false;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = nullptr;
    if (a == "--task" && (v = value(argc, argv, i)))
      task = v;
    else if (a == "--out" && (v = value(argc, argv, i)))
      out = v;
    else if (a == "--seed" && (v = value(argc, argv, i))) {
      if (!parse_u64(v, &seed))
        return std::fprintf(stderr, "inkctl generate: --seed: not a number: %s\n", v), kUsage;
      have_seed = true;
    } else if (a == "--count" && (v = value(argc, argv, i))) {
      if (!parse_u64(v, &count) || count == 0 || count > 100000)
        return std::fprintf(stderr, "inkctl generate: --count: expected 1..100000, got %s\n", v),
               kUsage;
    } else if (a == "--planner" && (v = value(argc, argv, i))) {
      if (!ink::parse_planner(v, &planner))
        return std::fprintf(stderr,
                            "inkctl generate: --planner: expected paper, anyangle or reference\n"),
               kUsage;
    } else {
      if (!v) std::fprintf(stderr, "inkctl generate: unknown option %s (see --help)\n", argv[i]);
      return kUsage;
    }
  }
  if (task.empty() || out.empty() || !have_seed) {
    std::fprintf(stderr, "inkctl generate: --task, --seed and --out are required (see --help)\n");
    return kUsage;
  }
  std::vector<std::string> tasks;
  if (task == "all")
    tasks = ink::paper_task_names();
  else if (std::find(ink::paper_task_names().begin(), ink::paper_task_names().end(), task) ==
           ink::paper_task_names().end()) {
    std::fprintf(stderr, "inkctl generate: --task: unknown task \"%s\"; tasks:", task.c_str());
    for (const auto& t : ink::paper_task_names()) std::fprintf(stderr, " %s", t.c_str());
    std::fprintf(stderr, " all\n");
    return kUsage;
  } else
    tasks = {task};
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec)
    return std::fprintf(stderr, "%s: cannot create directory: %s\n", out.c_str(),
                        ec.message().c_str()),
           kInputError;
  auto scorer = [planner](const ink::Scene& s, const std::vector<ink::OracleAction>& a) {
    return episode_total(s, a, planner);
  };
  int rc = kOk;
  for (const auto& t : tasks)
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t sd = seed + k;
      const std::string path = out + "/" + t + "-" + std::to_string(sd) + ".json";
      try {
        const ink::GeneratedTask g = ink::generate_task(t, sd, scorer);
        ink::save_scene(g.scene, path);
        std::printf("%s: reward before %.3f, after oracle %.3f (%d steps, %d attempts)\n",
                    path.c_str(), g.reward_before, g.reward_after, g.scene.episode_steps(),
                    g.attempts);
      } catch (const ink::Error& e) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
        rc = kFailed;
      }
    }
  return rc;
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

}  // namespace

int cmd_plan(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(
        argc < 2 ? stderr : stdout,
        "usage: inkctl plan FILE [--planner paper|anyangle|reference] [--oracle] [--json]\n"
        "                   [--png OUT.png] [--require-feasible]\n"
        "Plans circuit A (robot+ to power+), paints it as ink, then plans B, and prints per\n"
        "circuit: feasibility, length, direct length, paper reward, resistance, ink volume.\n"
        "For a circuit that cannot be drawn: what cuts its electrodes apart (objects, zones,\n"
        "the other circuit's ink) and where the cut is narrowest; for it and for a circuit\n"
        "that makes a detour: the single moves that would fix it (remove an object to the\n"
        "waste zone, a ramp across a zone or an ink line), each checked by re-planning, with\n"
        "the total reward before and after (--json: blocked_by, cut, suggestions).\n"
        "  --planner  anyangle (default: grid route pulled taut, 3D surface costs), paper\n"
        "             (the paper's double-layer A*), reference (dense-lattice A*, slow, for "
        "checking)\n"
        "  --oracle   first run the scene's task.oracle actions by the paper's episode rule\n"
        "  --json     machine-readable output on stdout\n"
        "  --png      picture: heightmap colour-mapped, labels, A red, B blue\n"
        "  --require-feasible  exit 1 when a circuit is infeasible\n"
        "exit: 0 planned (an infeasible circuit is a result, shown with its reason), 1 a circuit\n"
        "      is infeasible and --require-feasible was given, 2 usage, 3 bad scene\n");
    return argc < 2 ? kUsage : kOk;
  }
  std::string file, png;
  bool json = false, oracle = false, require_feasible = false;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = nullptr;
    if (a == "--json")
      json = true;
    else if (a == "--oracle")
      oracle = true;
    else if (a == "--require-feasible")
      require_feasible = true;
    else if (a == "--png" && (v = value(argc, argv, i)))
      png = v;
    else if (a == "--planner" && (v = value(argc, argv, i))) {
      if (!ink::parse_planner(v, &planner))
        return std::fprintf(
                   stderr,
                   "inkctl plan: --planner: expected paper, anyangle or reference, got %s\n", v),
               kUsage;
    } else if (!a.empty() && a[0] != '-' && file.empty())
      file = a;
    else {
      if (!v) std::fprintf(stderr, "inkctl plan: unexpected argument %s (see --help)\n", argv[i]);
      return kUsage;
    }
  }
  if (file.empty()) return std::fprintf(stderr, "inkctl plan: no scene file given\n"), kUsage;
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
  } else {
    plan = ink::plan_scene(scene, planner);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!png.empty()) {
    try {
      ink::write_plan_png(png, shown, &plan, 2);
    } catch (const ink::Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kInputError;
    }
  }
  const auto d0 = std::chrono::steady_clock::now();
  const std::array<ink::CircuitDiagnosis, 2> why = ink::diagnose_scene(shown, plan, planner);
  const double diag_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - d0).count();
  if (json) {
    nlohmann::ordered_json j;
    j["scene"] = file;
    j["planner"] = ink::to_string(planner);
    j["oracle"] = oracle;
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
    std::printf("scene %s  planner %s%s  (%.1f ms)\n", file.c_str(), ink::to_string(planner),
                oracle ? "  after oracle" : "", ms);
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
        std::printf("    %s %s: reward %.2f -> %.2f\n", s.text().c_str(),
                    !d.feasible ? (std::string("would make ") + ink::to_string(c.circuit) +
                                   " feasible")
                                      .c_str()
                                : "would shorten it",
                    s.reward_before, s.reward_after);
    }
    std::printf("  total reward %.3f  (weights %.2f / %.2f, mu %.2f)\n", plan.total_reward,
                scene.reward.weight_a, scene.reward.weight_b, scene.reward.mu);
    if (!oracle && !scene.task.oracle.empty())
      std::printf(
          "  the scene has an expert rearrangement (%zu steps): add --oracle to plan after it\n",
          scene.task.oracle.size());
  }
  const bool feasible = plan.circuits[0].feasible && plan.circuits[1].feasible;
  return feasible || !require_feasible ? kOk : kFailed;
}

}  // namespace inkctl
