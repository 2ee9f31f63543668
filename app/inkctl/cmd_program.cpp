// inkctl program | approve: a drawing plan from a scene and its actions, and the operator's
// approval recorded in the plan file. Wiring only: the work is core/program/plan_builder.h.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/inkctl/commands.h"
#include "core/planning/path_search.h"
#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

namespace inkctl {

namespace {

struct ProgramOptions {
  std::string scene_path, actions_path, out;
  bool oracle = false;
  ink::RigProfile rig = ink::RigProfile::ArmAndPump;
  ink::PlanBuilderOptions build;
};

int program(const ProgramOptions& opts) {
  const std::string& scene_path = opts.scene_path;
  const std::string& actions_path = opts.actions_path;
  const std::string& out = opts.out;
  const ink::PlanBuilderOptions& o = opts.build;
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
  po.rig = opts.rig;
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

struct ApproveOptions {
  std::string path, by, hash;
};

int approve(const ApproveOptions& o) {
  const std::string& path = o.path;
  const std::string& by = o.by;
  const std::string& want = o.hash;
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

}  // namespace

Command add_program(CLI::App& app) {
  auto o = std::make_shared<ProgramOptions>();
  CLI::App* c = add_command(
      app, "program", "make a drawing plan from a scene and its actions",
      "Turns a scene and its pick-and-place actions into a drawing plan: the pick-and-place\n"
      "steps, then both circuits planned by the paper's episode rule (inverted electrodes:\n"
      "circuit A one step before the last action) as ink strokes. The plan is not approved.\n"
      "exit: 0 plan written and valid, 1 written but a circuit has no path or the plan does\n"
      "      not validate (printed), or nothing written (bad action), 2 usage, 3 unreadable\n"
      "      or invalid scene or actions file");
  c->add_option("SCENE", o->scene_path, "scene file")->required();
  c->add_option("--out", o->out, "the plan file to write")->type_name("PLAN.json")->required();
  CLI::Option* oracle = c->add_flag("--oracle", o->oracle, "the scene's task.oracle (default)");
  c->add_option("--actions", o->actions_path,
                "an `inkctl sim --actions` list {\"actions\": [{pick, place}]}")
      ->type_name("FILE")
      ->excludes(oracle);
  add_planner(c, &o->build.planner);
  c->add_option("--speed", o->build.draw_speed, "tracing speed, m/s (default 0.02)")
      ->type_name("V")
      ->check(real("a speed > 0 (m/s)", [](double v) { return v > 0; }));
  c->add_option("--flow", o->build.flow, "pump rate, fraction of its maximum (0, 1] (default 0.5)")
      ->type_name("F")
      ->check(real("a fraction in (0, 1]", [](double v) { return v > 0 && v <= 1; }));
  add_enum(c, "--rig", &o->rig, {ink::RigProfile::ArmAndPump, ink::RigProfile::Grbl},
           "rig the summary's validation is for (default arm+pump)");
  return {c, [o] { return program(*o); }};
}

Command add_approve(CLI::App& app) {
  auto o = std::make_shared<ApproveOptions>();
  CLI::App* c = add_command(
      app, "approve", "record the operator's approval in a plan file",
      "Records the operator's approval in the plan file (name, UTC time and the plan's\n"
      "hash; the file is rewritten atomically). Refuses an invalid plan. With --hash,\n"
      "refuses unless the plan's hash is H (approve exactly what you reviewed).\n"
      "exit: 0 approved, 1 refused (invalid plan, hash differs, bad name), 2 usage,\n"
      "      3 plan file unreadable");
  c->add_option("PLAN", o->path, "plan file")->required();
  c->add_option("--by", o->by, "the operator's name")->type_name("NAME")->required();
  c->add_option("--hash", o->hash, "the plan hash that was reviewed")->type_name("H");
  return {c, [o] { return approve(*o); }};
}

}  // namespace inkctl
