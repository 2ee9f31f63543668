#include "core/learning/evaluator.h"

#include <algorithm>
#include <cmath>

#include "core/learning/demo_dataset.h"
#include "core/planning/episode.h"
#include "core/scene/task_generator.h"
#include "core/util/error.h"
#include "core/util/version.h"

namespace ink {

Agent policy_agent(const Policy& policy) {
  return [&policy](const Observation& o, const Environment&) {
    return policy.act(o.heightmap).action;
  };
}

Agent oracle_agent() {
  return [](const Observation&, const Environment& env) {
    Action a;
    if (!env.oracle_action(&a)) a = {{0.01, 0.01, 0}, {0.01, 0.01, 0}};
    return a;
  };
}

Agent random_agent(std::uint64_t seed) {
  auto state = std::make_shared<std::uint64_t>(seed * 0xD1B54A32D192ED03ull + 7);
  return [state](const Observation& o, const Environment&) {
    const double sx = o.heightmap.cols * o.heightmap.resolution;
    const double sy = o.heightmap.rows * o.heightmap.resolution;
    std::uint64_t* s = state.get();
    Action a;
    a.pick = {uniform01(s) * sx, uniform01(s) * sy, (uniform01(s) - 0.5) * M_PI};
    a.place = {uniform01(s) * sx, uniform01(s) * sy, (uniform01(s) - 0.5) * 2 * M_PI};
    return a;
  };
}

namespace {

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

/// Mean, standard error and success rate of the episodes.
void summarise(EvalReport* rep) {
  const double n = static_cast<double>(rep->episodes.size());
  if (n <= 0) return;
  double s = 0, ss = 0, ok = 0;
  for (const auto& e : rep->episodes) s += e.reward, ss += e.reward * e.reward, ok += e.success;
  rep->mean = s / n;
  rep->std_error = n > 1 ? std::sqrt(std::max(0.0, (ss - n * rep->mean * rep->mean) / (n - 1)) / n) : 0;
  rep->success_rate = ok / n;
}

}  // namespace

nlohmann::json EvalReport::to_json() const {
  nlohmann::json j;
  j["task"] = task;
  j["agent"] = agent;
  j["inkstudio"] = version_json();
  j["mean_reward"] = mean;
  j["std_error"] = std_error;
  j["success_rate"] = success_rate;
  j["episodes"] = episodes.size();
  j["skipped_seeds"] = skipped_seeds;
  j["pick_failures"] = pick_failures;
  j["place_failures"] = place_failures;
  j["per_episode"] = nlohmann::json::array();
  for (const auto& e : episodes) {
    nlohmann::json je = {{"seed", e.seed},
                         {"reward", e.reward},
                         {"reward_a", e.reward_a},
                         {"reward_b", e.reward_b},
                         {"success", e.success},
                         {"steps", e.steps},
                         {"pick_failures", e.pick_failures},
                         {"place_failures", e.place_failures},
                         {"step_log", nlohmann::json::array()}};
    for (const EvalStep& st : e.step_log) {
      nlohmann::json js = {{"pick", pose_json(st.action.pick)},
                           {"place", pose_json(st.action.place)},
                           {"pick_pixel", {st.pick_col, st.pick_row}},
                           {"place_pixel", {st.place_col, st.place_row}},
                           {"pick_status", ink::to_string(st.pick)},
                           {"place_status", ink::to_string(st.place)}};
      if (st.has_oracle)
        js["oracle"] = {{"pick", pose_json(st.oracle.pick)}, {"place", pose_json(st.oracle.place)}};
      je["step_log"].push_back(js);
    }
    j["per_episode"].push_back(je);
  }
  return j;
}

namespace {

/// Runs the episode that `env` was just reset to (first observation `obs`) with `agent`.
EpisodeResult run_reset_episode(Environment& env, Observation obs, const Agent& agent,
                                std::uint64_t seed) {
  EpisodeResult er;
  er.seed = seed;
  bool feasible[2] = {false, false};
  auto note = [&](const std::vector<CircuitPlan>& drawn) {
    for (const CircuitPlan& c : drawn) {
      const int k = c.circuit == CircuitId::A ? 0 : 1;
      feasible[k] = c.feasible;
      (k ? er.reward_b : er.reward_a) = c.reward;
    }
  };
  note(env.drawn_at_reset());
  while (env.steps_taken() < env.episode_steps()) {
    EvalStep st;
    st.has_oracle = env.oracle_action(&st.oracle);
    st.action = agent(obs, env);
    const double res = obs.heightmap.resolution > 0 ? obs.heightmap.resolution : 1;
    st.pick_col = static_cast<int>(std::floor(st.action.pick.x / res));
    st.pick_row = static_cast<int>(std::floor(st.action.pick.y / res));
    st.place_col = static_cast<int>(std::floor(st.action.place.x / res));
    st.place_row = static_cast<int>(std::floor(st.action.place.y / res));
    const StepResult r = env.step(st.action);
    st.pick = r.info.pick;
    st.place = r.info.place;
    er.step_log.push_back(st);
    ++er.steps;
    er.pick_failures += r.info.pick != PrimitiveStatus::Ok;
    er.place_failures += r.info.pick == PrimitiveStatus::Ok && r.info.place != PrimitiveStatus::Ok;
    note(r.info.drawn);
    if (r.done) er.reward = r.reward;
    obs = r.observation;
  }
  er.success = feasible[0] && feasible[1];
  return er;
}

void add_episode(EvalReport* rep, EpisodeResult er, const ProgressFn& progress, int episodes) {
  rep->pick_failures += er.pick_failures;
  rep->place_failures += er.place_failures;
  rep->episodes.push_back(std::move(er));
  const EpisodeResult& e = rep->episodes.back();
  if (progress)
    progress(static_cast<double>(rep->episodes.size()) / episodes,
             "episode " + std::to_string(rep->episodes.size()) + " seed " +
                 std::to_string(e.seed) + " reward " + std::to_string(e.reward));
}

}  // namespace

EvalReport evaluate(Environment& env, const std::string& task, int episodes, std::uint64_t seed,
                    const Agent& agent, const std::string& agent_name, const ProgressFn& progress,
                    const CancelToken* cancel) {
  EvalReport rep;
  rep.task = task;
  rep.agent = agent_name;
  for (int i = 0; static_cast<int>(rep.episodes.size()) < episodes && i < 3 * episodes + 20; ++i) {
    if (cancel && cancel->cancelled()) {
      rep.cancelled = true;
      break;
    }
    const std::uint64_t s = test_seed(seed, i);
    Observation obs;
    try {
      obs = env.reset(task, s);
    } catch (const Error&) {
      ++rep.skipped_seeds;
      continue;
    }
    add_episode(&rep, run_reset_episode(env, std::move(obs), agent, s), progress, episodes);
  }
  summarise(&rep);
  return rep;
}

EvalReport evaluate_scene(Environment& env, const Scene& scene, const std::string& name,
                          int episodes, std::uint64_t seed, const Agent& agent,
                          const std::string& agent_name, const ProgressFn& progress,
                          const CancelToken* cancel) {
  EvalReport rep;
  rep.task = name;
  rep.agent = agent_name;
  for (int i = 0; i < episodes; ++i) {
    if (cancel && cancel->cancelled()) {
      rep.cancelled = true;
      break;
    }
    const std::uint64_t s = seed + static_cast<std::uint64_t>(i);
    Observation obs = env.reset(scene, s);
    add_episode(&rep, run_reset_episode(env, std::move(obs), agent, s), progress, episodes);
  }
  summarise(&rep);
  return rep;
}

EvalReport evaluate_noop(const std::string& task, int episodes, std::uint64_t seed,
                         PlannerKind planner, const CancelToken* cancel) {
  EvalReport rep;
  rep.task = task;
  rep.agent = "noop";
  const EpisodeScorer scorer = [planner](const Scene& s, const std::vector<OracleAction>& a) {
    return run_episode(s, a, planner).total_reward;
  };
  for (int i = 0; static_cast<int>(rep.episodes.size()) < episodes && i < 3 * episodes + 20; ++i) {
    if (cancel && cancel->cancelled()) {
      rep.cancelled = true;
      break;
    }
    EpisodeResult er;
    er.seed = test_seed(seed, i);
    Scene scene;
    try {
      scene = generate_task(task, er.seed, scorer).scene;
    } catch (const Error&) {
      ++rep.skipped_seeds;
      continue;
    }
    rep.episodes.push_back(noop_episode(scene, er.seed, planner, cancel));
  }
  summarise(&rep);
  return rep;
}

EpisodeResult noop_episode(const Scene& scene, std::uint64_t seed, PlannerKind planner,
                           const CancelToken* cancel) {
  EpisodeResult er;
  er.seed = seed;
  const EpisodeOutcome o = run_episode(scene, {}, planner, cancel);
  er.reward = o.total_reward;
  er.reward_a = o.circuits[0].reward;
  er.reward_b = o.circuits[1].reward;
  er.success = o.circuits[0].feasible && o.circuits[1].feasible;
  return er;
}

}  // namespace ink
