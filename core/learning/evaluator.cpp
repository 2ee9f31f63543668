#include "core/learning/evaluator.h"

#include <cmath>

#include "core/learning/demo_dataset.h"
#include "core/util/error.h"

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

nlohmann::json EvalReport::to_json() const {
  nlohmann::json j;
  j["task"] = task;
  j["agent"] = agent;
  j["mean_reward"] = mean;
  j["std_error"] = std_error;
  j["episodes"] = episodes.size();
  j["skipped_seeds"] = skipped_seeds;
  j["pick_failures"] = pick_failures;
  j["place_failures"] = place_failures;
  j["per_episode"] = nlohmann::json::array();
  for (const auto& e : episodes)
    j["per_episode"].push_back({{"seed", e.seed},
                                {"reward", e.reward},
                                {"steps", e.steps},
                                {"pick_failures", e.pick_failures},
                                {"place_failures", e.place_failures}});
  return j;
}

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
    EpisodeResult er;
    er.seed = test_seed(seed, i);
    Observation obs;
    try {
      obs = env.reset(task, er.seed);
    } catch (const Error&) {
      ++rep.skipped_seeds;
      continue;
    }
    while (env.steps_taken() < env.episode_steps()) {
      const StepResult r = env.step(agent(obs, env));
      ++er.steps;
      er.pick_failures += r.info.pick != PrimitiveStatus::Ok;
      er.place_failures +=
          r.info.pick == PrimitiveStatus::Ok && r.info.place != PrimitiveStatus::Ok;
      if (r.done) er.reward = r.reward;
      obs = r.observation;
    }
    rep.pick_failures += er.pick_failures;
    rep.place_failures += er.place_failures;
    rep.episodes.push_back(er);
    if (progress)
      progress(static_cast<double>(rep.episodes.size()) / episodes,
               "episode " + std::to_string(rep.episodes.size()) + " seed " +
                   std::to_string(er.seed) + " reward " + std::to_string(er.reward));
  }
  const double n = static_cast<double>(rep.episodes.size());
  if (n > 0) {
    double s = 0, ss = 0;
    for (const auto& e : rep.episodes) s += e.reward, ss += e.reward * e.reward;
    rep.mean = s / n;
    rep.std_error =
        n > 1 ? std::sqrt(std::max(0.0, (ss - n * rep.mean * rep.mean) / (n - 1)) / n) : 0;
  }
  return rep;
}

}  // namespace ink
