// inkctl program | approve: a drawing plan from a scene and its actions, and the operator's
// approval recorded in the plan file. Wiring only: the work is core/program/plan_builder.h.
#include <cstdio>
#include <string>
#include <vector>

#include "app/inkctl/cli_args.h"
#include "app/inkctl/commands.h"
#include "core/planning/path_search.h"
#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

namespace inkctl {

namespace {

bool positive(const char* s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (!end || *end || end == s || !(v > 0)) return false;
  *out = v;
  return true;
}

}  // namespace

int cmd_program(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(
        argc < 2 ? stderr : stdout,
        "usage: inkctl program SCENE [--oracle | --actions A.json] --out PLAN.json [options]\n"
        "Turns a scene and its pick-and-place actions into a drawing plan: the pick-and-place\n"
        "steps, then both circuits planned by the paper's episode rule (inverted electrodes:\n"
        "circuit A one step before the last action) as ink strokes. The plan is not approved.\n"
        "  --oracle            the scene's task.oracle (default)\n"
        "  --actions FILE      an `inkctl sim --actions` list {\"actions\": [{pick, place}]}\n"
        "  --planner P         paper | anyangle (default) | reference\n"
        "  --speed V           tracing speed, m/s (default 0.02)\n"
        "  --flow F            pump rate, fraction of its maximum (0, 1] (default 0.5)\n"
        "  --rig arm+pump|grbl rig the summary's validation is for (default arm+pump)\n"
        "exit: 0 plan written and valid, 1 written but a circuit has no path or the plan does\n"
        "      not validate (printed), or nothing written (bad action), 2 usage, 3 unreadable\n"
        "      or invalid scene or actions file\n");
    return argc < 2 ? kUsage : kOk;
  }
  std::string scene_path, actions_path, out, rig = "arm+pump";
  bool oracle = false;
  ink::PlanBuilderOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--oracle") {
      oracle = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      if (!scene_path.empty()) {
        std::fprintf(stderr, "inkctl program: more than one scene (%s)\n", a.c_str());
        return kUsage;
      }
      scene_path = a;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "inkctl program: %s needs a value (or is unknown)\n", a.c_str());
      return kUsage;
    }
    const char* v = argv[++i];
    bool ok = true;
    if (a == "--actions")
      actions_path = v;
    else if (a == "--out")
      out = v;
    else if (a == "--planner")
      ok = ink::parse_planner(v, &o.planner);
    else if (a == "--speed")
      ok = positive(v, &o.draw_speed);
    else if (a == "--flow")
      ok = positive(v, &o.flow) && o.flow <= 1;
    else if (a == "--rig")
      ok = (rig = v) == "arm+pump" || rig == "grbl";
    else {
      std::fprintf(stderr, "inkctl program: unknown option %s\n", a.c_str());
      return kUsage;
    }
    if (!ok) {
      std::fprintf(stderr, "inkctl program: bad value \"%s\" for %s\n", v, a.c_str());
      return kUsage;
    }
  }
  if (scene_path.empty() || out.empty()) {
    std::fprintf(stderr, "inkctl program: need SCENE and --out (see --help)\n");
    return kUsage;
  }
  if (oracle && !actions_path.empty()) {
    std::fprintf(stderr, "inkctl program: --oracle and --actions exclude each other\n");
    return kUsage;
  }
  ink::Scene scene;
  std::vector<ink::OracleAction> moves;
  try {
    scene = ink::load_scene(scene_path);
    if (actions_path.empty()) {
      if (scene.task.oracle.empty()) {
        std::fprintf(stderr, "%s:task.oracle: no --actions given and the scene has no oracle\n",
                     scene_path.c_str());
        return kInputError;
      }
      moves = scene.task.oracle;
    } else {
      const std::vector<ink::Action> actions = ink::load_actions(actions_path);
      try {
        moves = ink::moves_from_actions(scene, actions);
      } catch (const ink::Error& e) {  // a pick that grasps nothing: the file's fault
        std::fprintf(stderr, "%s:%s: %s\n", actions_path.c_str(), e.field().c_str(),
                     e.reason().c_str());
        return kFailed;
      }
    }
  } catch (const ink::SceneError& e) {
    for (const auto& is : e.issues())
      std::fprintf(stderr, "%s:%s: %s\n", scene_path.c_str(), is.field.c_str(), is.reason.c_str());
    return kInputError;
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  }
  const ink::PlanBuildResult r = ink::build_plan(scene, moves, o);
  if (r.status == ink::PlanBuildStatus::InvalidScene ||
      r.status == ink::PlanBuildStatus::BadAction) {
    for (const auto& m : r.messages) std::fprintf(stderr, "%s:%s\n", scene_path.c_str(), m.c_str());
    return r.status == ink::PlanBuildStatus::InvalidScene ? kInputError : kFailed;
  }
  try {
    ink::save_plan(r.plan, out);
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kFailed;
  }
  ink::ProgramOptions po;
  po.rig = rig == "grbl" ? ink::RigProfile::Grbl : ink::RigProfile::ArmAndPump;
  const ink::PlanSummary s = ink::summarize_plan(r.plan, po);
  for (std::size_t i = 0; i < s.steps.size(); ++i) {
    const ink::StepSummary& st = s.steps[i];
    std::printf("step %zu: %s", i, st.title.c_str());
    if (st.kind == ink::PlanStep::Kind::Stroke)
      std::printf(", %.1f ohm, %.3f ml", st.resistance, st.ink_volume * 1e6);
    std::printf(", %.1f s\n", st.seconds);
  }
  for (const auto& m : r.messages) std::printf("note: %s\n", m.c_str());
  for (const auto& w : s.warnings) std::printf("warning: %s\n", w.c_str());
  for (const auto& p : s.problems)
    std::fprintf(stderr, "%s:%s: %s\n", out.c_str(), p.field.c_str(), p.reason.c_str());
  std::printf(
      "plan %s: %zu steps, %zu program lines, ink %.1f mm (%.3f ml), about %.0f s, "
      "reward %.4f, hash %s (not approved)\n",
      out.c_str(), r.plan.steps.size(), s.program.lines.size(), s.ink_length * 1000,
      s.ink_volume * 1e6, s.seconds, r.total_reward, s.hash.c_str());
  return r.status == ink::PlanBuildStatus::Ok && s.problems.empty() && r.circuits[0].feasible &&
                 r.circuits[1].feasible
             ? kOk
             : kFailed;
}

int cmd_approve(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl approve PLAN.json --by NAME [--hash H]\n"
                 "Records the operator's approval in the plan file (name, UTC time and the plan's\n"
                 "hash; the file is rewritten atomically). Refuses an invalid plan. With --hash,\n"
                 "refuses unless the plan's hash is H (approve exactly what you reviewed).\n"
                 "exit: 0 approved, 1 refused (invalid plan, hash differs, bad name), 2 usage,\n"
                 "      3 plan file unreadable\n");
    return argc < 2 ? kUsage : kOk;
  }
  std::string path, by, want;
  bool have_by = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) {
      if (!path.empty()) {
        std::fprintf(stderr, "inkctl approve: more than one plan (%s)\n", a.c_str());
        return kUsage;
      }
      path = a;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "inkctl approve: %s needs a value (or is unknown)\n", a.c_str());
      return kUsage;
    }
    const char* v = argv[++i];
    if (a == "--by") {
      by = v;
      have_by = true;
    } else if (a == "--hash") {
      want = v;
    } else {
      std::fprintf(stderr, "inkctl approve: unknown option %s\n", a.c_str());
      return kUsage;
    }
  }
  if (path.empty() || !have_by) {
    std::fprintf(stderr, "inkctl approve: need PLAN.json and --by NAME (see --help)\n");
    return kUsage;
  }
  ink::DrawingPlan plan;
  try {
    plan = ink::load_plan(path);
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  }
  const std::string hash = ink::plan_hash(plan);
  if (!want.empty() && want != hash) {
    std::fprintf(stderr, "%s: refusing: the plan's hash is %s, not the reviewed %s\n", path.c_str(),
                 hash.c_str(), want.c_str());
    return kFailed;
  }
  const auto issues = ink::validate_plan(plan);
  if (!issues.empty()) {
    for (const auto& i : issues)
      std::fprintf(stderr, "%s:%s: %s\n", path.c_str(), i.field.c_str(), i.reason.c_str());
    std::fprintf(stderr, "%s: refusing to approve an invalid plan\n", path.c_str());
    return kFailed;
  }
  const ink::ApprovalState before = ink::approval_state(plan);
  try {
    ink::approve_plan(&plan, by);
    ink::save_plan(plan, path);
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s:%s: %s\n", path.c_str(), e.field().c_str(), e.reason().c_str());
    return kFailed;
  }
  std::printf("%s: approved by %s at %s, hash %s%s\n", path.c_str(), plan.approval.by.c_str(),
              plan.approval.at.c_str(), plan.approval.hash.c_str(),
              before == ink::ApprovalState::Stale ? " (replaces a stale approval)" : "");
  return kOk;
}

}  // namespace inkctl
