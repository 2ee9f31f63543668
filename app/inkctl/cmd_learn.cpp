// inkctl demos / train / infer / eval / table: Transporter learning on the simulated rig.
// Wiring only: the work is in core/learning.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/inkctl/commands.h"
#include "core/learning/evaluator.h"
#include "core/learning/heatmap_picture.h"
#include "core/learning/paper_table.h"
#include "core/learning/trainer.h"
#include "core/learning/training_parameters.h"
#include "core/perception/heightmap_fusion.h"
#include "core/perception/rgbd_capture.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace inkctl {
namespace {

/// Options of a learning command: `cmd` tells which were given.
struct Given {
  const CLI::App* cmd = nullptr;
  bool has(const char* name) const { return cmd->count(name) > 0; }
};

/// A whole number from `lo` (0 where it means "the default") to the maximum core declares
/// for `key` (core/learning/training_parameters.h, the Training dock's range too).
CLI::Validator upto(const char* key, std::uint64_t lo) {
  return whole(lo, static_cast<std::uint64_t>(ink::training_parameter(key).max));
}

/// The learning profiles (core/learning/paper_table.h, is_learning_profile()).
const std::vector<std::string>& profile_names() {
  static const std::vector<std::string> names = {"paper", "quick"};
  return names;
}

/// --threads T (at least 1; default the CPUs this process may use).
CLI::Option* add_threads(CLI::App* cmd, std::uint64_t* threads) {
  *threads = static_cast<std::uint64_t>(ink::default_threads());
  return cmd->add_option("--threads", *threads, "default: the CPUs this process may use")
      ->type_name("T")
      ->check(whole(1));
}

/// Runs `body`, mapping file errors to exit 3 and other exceptions to exit 1.
template <typename F>
int guarded(const char* cmd, F body) {
  try {
    return body();
  } catch (const CLI::ParseError&) {  // a usage error: run_cli prints it
    throw;
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inkctl %s: %s\n", cmd, e.what());
    return kFailed;
  }
}

struct DemosOptions : Given {
  std::string task, out, stats;
  std::uint64_t n = 0, seed = 0;
  double threshold = 0.9;
  bool json = false;
};

int demos(const DemosOptions& a) {
  if (a.has("--stats"))
    return guarded("demos", [&] {
      ink::DemoStatistics sums;
      for (const auto& e : std::filesystem::directory_iterator(a.stats))
        if (e.is_directory())
          ink::accumulate_statistics(ink::DemoDataset::load(e.path().string()), &sums);
      const ink::DemoStatistics s = ink::finish_statistics(sums);
      if (a.json)
        std::cout << nlohmann::ordered_json{{"pixels", s.pixels},
                                            {"color_mean", s.color_mean},
                                            {"color_std", s.color_std},
                                            {"height_mean_m", s.height_mean},
                                            {"height_std_m", s.height_std}}
                         .dump(2)
                  << "\n";
      else
        std::printf(
            "pixels %lld: colour mean %.4f std %.4f (c / 255), height mean %.5f m std %.5f m\n",
            s.pixels, s.color_mean, s.color_std, s.height_mean, s.height_std);
      return static_cast<int>(kOk);
    });
  for (const char* name : {"--task", "--n", "--out"})
    if (!a.has(name)) usage_error(name, "required (or --stats DIR)");
  ink::DemoOptions o;
  o.task = a.task;
  o.episodes = static_cast<int>(a.n);
  o.seed = a.seed;
  o.threshold = a.threshold;
  return guarded("demos", [&] {
    ink::Environment env;
    const auto t0 = std::chrono::steady_clock::now();
    const ink::DemoReport r = ink::generate_demos(env, o, a.out, print_progress);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    end_progress();
    if (a.json) {
      nlohmann::ordered_json j = {{"task", o.task},         {"accepted", r.accepted},
                                  {"rejected", r.rejected}, {"threshold", o.threshold},
                                  {"no_scene", r.no_scene}, {"tries", r.tries},
                                  {"seconds", s},           {"accepted_seeds", r.accepted_seeds}};
      j["rejected_seeds"] = nlohmann::ordered_json::array();
      for (auto [sd, rew] : r.rejected_seeds)
        j["rejected_seeds"].push_back({{"seed", sd}, {"reward", rew}});
      std::cout << j.dump(2) << "\n";
      return r.accepted >= o.episodes ? kOk : kFailed;
    }
    std::printf(
        "%s: %d accepted, %d rejected (reward < %.2f), %d seeds without a scene, %d tried, "
        "%.1f s\n",
        o.task.c_str(), r.accepted, r.rejected, o.threshold, r.no_scene, r.tries, s);
    for (auto [sd, rew] : r.rejected_seeds)
      if (rew >= 0)
        std::printf("  rejected seed %llu: reward %.4f\n", static_cast<unsigned long long>(sd),
                    rew);
    return r.accepted >= o.episodes ? kOk : kFailed;
  });
}

}  // namespace

Command add_demos(CLI::App& app) {
  auto o = std::make_shared<DemosOptions>();
  CLI::App* c = add_command(
      app, "demos", "record reward-filtered oracle demonstrations of a task",
      "inkctl demos --task T --n N --out DIR [--seed S] [--threshold R]\n"
      "inkctl demos --stats DIR   (colour and height statistics of DIR/*/)\n"
      "Runs oracle episodes of task T (train seeds 2 (S + i), i = 0, 1, ...) in the\n"
      "simulation and keeps those whose final reward reaches R (default 0.9) until N\n"
      "are kept: DIR/T/episode_<seed>.inkdemo (format: docs/learning.md) and\n"
      "DIR/T/demos.json (accepted and rejected seeds). Rerunning resumes.\n"
      "--json: the report as one JSON document on stdout (accepted, rejected, seeds...).\n"
      "exit: 0 N episodes kept, 1 fewer (too many rejected), 2 usage, 3 bad file");
  o->cmd = c;
  add_task(c, &o->task, "the paper task");
  c->add_option("--n", o->n, "episodes to keep")->type_name("N")->check(upto("demos", 1));
  c->add_option("--out", o->out, "output folder (DIR/T/)")->type_name("DIR");
  add_seed(c, &o->seed, "base seed (default 0)");
  c->add_option("--threshold", o->threshold, "final reward an episode must reach (default 0.9)")
      ->type_name("R")
      ->check(real("a number", [](double) { return true; }));
  c->add_option("--stats", o->stats, "print the colour and height statistics of DIR/*/ instead")
      ->type_name("DIR");
  c->add_flag("--json", o->json, "machine-readable result on stdout");
  return {c, [o] { return demos(*o); }};
}

namespace {

struct TrainOptions : Given {
  std::string data, out, profile = "paper", labels = "canonical", snapshots;
  std::uint64_t demos = 0, iters = 0, seed = 0, every = 100, threads = 1, extend_to = 0;
  bool resume = false, no_augment = false, no_frame = false;
  ink::AugmentKind augment = ink::AugmentKind::Ravens;
  ink::AugmentFill fill = ink::AugmentFill::Median;
  ink::WeightInit init = ink::WeightInit::Glorot;
};

int train(const TrainOptions& a) {
  const std::string& profile = a.profile;
  const std::string& labels = a.labels;
  const std::uint64_t demos = a.demos, iters = a.iters, seed = a.seed, every = a.every,
                      threads = a.threads, extend_to = a.extend_to;
  const ink::WeightInit init = a.init;
  ink::AugmentKind augment_kind = a.augment;
  if (a.no_augment) {
    if (a.has("--augment") && augment_kind != ink::AugmentKind::None)
      usage_error("--no-augment",
                  std::string("contradicts --augment ") + ink::to_string(augment_kind));
    augment_kind = ink::AugmentKind::None;
  }
  std::vector<int> snapshots;
  for (const std::string& tok :
       a.has("--snapshots") ? split_list(a.snapshots) : std::vector<std::string>{})
    snapshots.push_back(std::stoi(tok));  // checked by whole(1) when parsed
  return guarded("train", [&] {
    const std::string data = ink::demo_task_dir(a.data);
    const ink::DemoDataset ds = ink::DemoDataset::load(data, static_cast<int>(demos));
    if (ds.size() == 0) throw ink::Error(data, "", "no demonstrations");
    const std::string& out = a.out;
    if (!a.resume && ink::Trainer::has_checkpoint(out))
      usage_error("--out", out + " already holds a run (use --resume or another --out)");
    const ink::LearningProfile p = ink::learning_profile(profile);
    ink::TrainConfig tc;
    tc.policy = p.policy;
    tc.policy.threads = static_cast<int>(threads);
    tc.policy.seed = seed;
    tc.iterations = iters ? static_cast<int>(iters) : p.iterations;
    tc.checkpoint_every = static_cast<int>(every);
    tc.seed = seed;
    tc.augmentation.kind = augment_kind;
    tc.augmentation.fill = a.fill;
    tc.policy.init = init;
    tc.policy.attention_frame = !a.no_frame;
    tc.canonical_bins = labels == "canonical";
    tc.profile = profile;
    tc.snapshots = snapshots;
    ink::Trainer t = a.resume ? ink::Trainer::resume(ds, out, static_cast<int>(threads))
                              : ink::Trainer(tc, ds, out);
    if (a.resume) {
      // A resumed run continues as it was started: settings given again must agree.
      const ink::TrainConfig& c = t.config();
      std::string clash;
      if (a.has("--profile") && profile != c.profile)
        clash = "profile " + c.profile + ", not " + profile;
      else if (a.has("--iters") && tc.iterations != c.iterations)
        clash = std::to_string(c.iterations) + " iterations, not " + std::to_string(tc.iterations);
      else if (a.has("--seed") && seed != c.seed)
        clash = "seed " + std::to_string(c.seed) + ", not " + std::to_string(seed);
      else if ((a.has("--augment") || a.has("--no-augment")) && augment_kind != c.augmentation.kind)
        clash = std::string("--augment ") + ink::to_string(c.augmentation.kind) + ", not " +
                ink::to_string(augment_kind);
      else if (a.has("--augment-fill") && a.fill != c.augmentation.fill)
        clash = std::string("--augment-fill ") + ink::to_string(c.augmentation.fill) + ", not " +
                ink::to_string(a.fill);
      else if (a.has("--no-attention-frame") && c.policy.attention_frame)
        clash = "the attention's frame, not --no-attention-frame";
      else if (a.has("--init") && init != c.policy.init)
        clash = std::string("--init ") + ink::to_string(c.policy.init) + ", not " +
                ink::to_string(init);
      else if (a.has("--labels") && (labels == "canonical") != c.canonical_bins)
        clash =
            std::string("--labels ") + (c.canonical_bins ? "canonical" : "raw") + ", not " + labels;
      if (!clash.empty())
        throw ink::Error(ink::Trainer::checkpoint_file(out), "",
                         "the run was started with " + clash +
                             "; --resume continues it as it was (drop the option or use another "
                             "--out)");
      if (a.has("--extend-to") && static_cast<int>(extend_to) < t.iteration())
        throw ink::Error(ink::Trainer::checkpoint_file(out), "iteration",
                         "the run is at iteration " + std::to_string(t.iteration()) +
                             ", beyond --extend-to " + std::to_string(extend_to));
      t.extend(a.has("--extend-to") ? static_cast<int>(extend_to) : t.config().iterations,
               snapshots);
    }
    std::printf("training on %d demonstrations of %s, %s profile, from iteration %d\n", ds.size(),
                data.c_str(), t.config().profile.c_str(), t.iteration());
    t.run(print_progress);
    end_progress();
    const auto& l = t.losses();
    if (!l.empty())
      std::printf("iteration %d: attention loss %.4f, transport loss %.4f, %.1f s\n",
                  l.back().iteration, l.back().attention, l.back().transport, l.back().seconds);
    std::printf("checkpoint %s\n", ink::Trainer::checkpoint_file(out).c_str());
    return static_cast<int>(kOk);
  });
}

}  // namespace

Command add_train(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* c = add_command(
      app, "train", "train the Transporter policy on demonstrations",
      "Trains the Transporter policy on the first N (default all) demonstrations of\n"
      "DIR (a task folder written by inkctl demos, or the --out folder of inkctl\n"
      "demos when it holds one task): cross-entropy, Adam 1e-4, batch 1, I\n"
      "iterations (default: the profile's, paper 1000). Writes\n"
      "CKPT_DIR/checkpoint.inkckpt every K iterations (default 100) and at the end,\n"
      "and CKPT_DIR/loss.csv. --resume continues the run in CKPT_DIR as it was\n"
      "started (--profile, --iters or --seed given again must agree).\n"
      "--augment: the random rigid transform of each sample: ravens (default:\n"
      "rotation ~ N(0, 60 deg), shift ~ N(0, min(H, W) / 6) px), uniform (rotation\n"
      "over the full circle, shift +-20 px: the earlier default), none\n"
      "(--no-augment is the same). --augment-fill: what fills the area a transform\n"
      "uncovers: median (default: each channel's median over the image, the table)\n"
      "or black (raw black at height 0: the earlier default).\n"
      "--no-attention-frame: the attention sees the bare image (the earlier default)\n"
      "instead of the image in a frame of crop / 2 px of table (each channel's median).\n"
      "--init: glorot (default: "
      "Glorot-uniform weights,\n"
      "zero biases, transport logits scaled by 1 / sqrt(crop^2 x 3)) or torch\n"
      "(LibTorch's default, unscaled: the earlier default). --labels: canonical\n"
      "(default: one rotation bin for turns that map a symmetric object onto\n"
      "itself) or raw (the oracle's bin). All recorded in the checkpoint.\n"
      "--snapshots: keep a copy of the checkpoint at these iterations as\n"
      "CKPT_DIR/snapshot_<I>.inkckpt (evaluate one run at several budgets).\n"
      "--extend-to I (with --resume): continue a finished or interrupted run to I\n"
      "iterations; it reaches what a run started with --iters I reaches.\n"
      "exit: 0 trained, 2 usage, 3 bad demonstration or checkpoint file");
  o->cmd = c;
  c->add_option("--data", o->data, "the demonstrations")->type_name("DIR")->required();
  c->add_option("--out", o->out, "the run folder")->type_name("CKPT_DIR")->required();
  c->add_option("--demos", o->demos, "use the first N demonstrations (default all)")
      ->type_name("N")
      ->check(upto("demos", 0));
  c->add_option("--iters", o->iters, "iterations (default: the profile's)")
      ->type_name("I")
      ->check(upto("iters", 0));
  c->add_option("--profile", o->profile, "paper (default) or quick")
      ->check(one_of(profile_names()));
  add_seed(c, &o->seed, "default 0");
  add_threads(c, &o->threads);
  c->add_option("--checkpoint-every", o->every, "iterations between checkpoints (default 100)")
      ->type_name("K")
      ->check(upto("checkpoint-every", 0));
  add_enum(c, "--augment", &o->augment,
           {ink::AugmentKind::Ravens, ink::AugmentKind::Uniform, ink::AugmentKind::None},
           "ravens (default), uniform or none");
  c->add_flag("--no-augment", o->no_augment, "the same as --augment none");
  add_enum(c, "--augment-fill", &o->fill, {ink::AugmentFill::Median, ink::AugmentFill::Black},
           "median (default) or black");
  c->add_flag("--no-attention-frame", o->no_frame,
              "the attention sees the bare image, no table-coloured frame");
  add_enum(c, "--init", &o->init, {ink::WeightInit::Glorot, ink::WeightInit::Torch},
           "glorot (default) or torch");
  c->add_option("--labels", o->labels, "canonical (default) or raw")
      ->check(one_of({"canonical", "raw"}));
  c->add_option("--snapshots", o->snapshots, "iterations to keep a checkpoint of")
      ->type_name("I1,I2,..")
      ->check(list_of(whole(1, 1000000000)));
  CLI::Option* resume = c->add_flag("--resume", o->resume, "continue the run in CKPT_DIR");
  c->add_option("--extend-to", o->extend_to, "with --resume, continue the run to I iterations")
      ->type_name("I")
      ->check(whole(1))
      ->needs(resume);
  return {c, [o] { return train(*o); }};
}

namespace {

nlohmann::json action_json(const ink::Action& a) {
  auto pose = [](const ink::Pose2& p) {
    return nlohmann::json{{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
  };
  return {{"pick", pose(a.pick)}, {"place", pose(a.place)}};
}

struct InferOptions : Given {
  std::string checkpoint, scene, demo, capture, png, actions;
  std::uint64_t seed = 0, threads = 1;
};

int infer(const InferOptions& a) {
  const std::uint64_t seed = a.seed, threads = a.threads;
  if (!a.has("--demo") && !a.has("--scene") && !a.has("--capture"))
    usage_error("--scene, --demo or --capture", "one is required");
  return guarded("infer", [&] {
    const ink::Policy policy =
        ink::load_policy(a.checkpoint, static_cast<int>(std::max<std::uint64_t>(1, threads)));
    ink::FusedHeightmap obs;
    if (a.has("--demo")) {
      obs = ink::load_demo(a.demo).steps.at(0).observation;
    } else if (a.has("--capture")) {
      ink::Workspace ws;
      if (a.has("--scene")) {
        try {
          ws = ink::load_scene(a.scene).workspace;
        } catch (const ink::SceneError& e) {
          for (const auto& is : e.issues())
            std::fprintf(stderr, "%s:%s: %s\n", a.scene.c_str(), is.field.c_str(),
                         is.reason.c_str());
          return static_cast<int>(kInputError);
        }
      }
      const ink::RgbdCapture cap = ink::load_capture(a.capture);
      obs = ink::HeightmapFusion(cap.cameras, ws).fuse(cap.images);
    } else {
      ink::Scene scene;
      try {
        scene = ink::load_scene(a.scene);
      } catch (const ink::SceneError& e) {
        for (const auto& is : e.issues())
          std::fprintf(stderr, "%s:%s: %s\n", a.scene.c_str(), is.field.c_str(), is.reason.c_str());
        return static_cast<int>(kInputError);
      }
      ink::Environment env;
      obs = env.reset(scene, seed).heightmap;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ink::PolicyOutput out = policy.act(obs);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ink::write_heatmaps_png(a.png, obs, out);
    nlohmann::json j = {{"actions", nlohmann::json::array({action_json(out.action)})},
                        {"pick_pixel", {out.pick_pixel.col, out.pick_pixel.row}},
                        {"place_pixel", {out.place_pixel.col, out.place_pixel.row}},
                        {"place_bin", out.place_bin},
                        {"seconds", s}};
    if (a.has("--actions")) ink::write_file_atomic(a.actions, j.dump(2) + "\n");
    std::printf("%s\n", j.dump(2).c_str());
    return static_cast<int>(kOk);
  });
}

}  // namespace

Command add_infer(CLI::App& app) {
  auto o = std::make_shared<InferOptions>();
  CLI::App* c = add_command(
      app, "infer", "policy heatmaps (PNG) and action (JSON) for a scene",
      "Runs the policy on the observation of a scene (rendered and fused like the\n"
      "simulation's first observation), on the first step of a demonstration file, or\n"
      "on a capture folder (real or simulated RGB-D frames with their intrinsics and\n"
      "poses, docs/simulation.md), fused into the heightmap over the workspace of\n"
      "--scene when given, else the default 0.8 x 0.6 m one.\n"
      "OUT: pick heatmap over the colormap (argmax marked), the k place heatmaps below\n"
      "as small multiples (+y up). The action goes to stdout (JSON) and to --actions in the\n"
      "`inkctl sim --actions` format.\n"
      "exit: 0 ok, 2 usage, 3 bad checkpoint, scene or demonstration file");
  o->cmd = c;
  c->add_option("--checkpoint", o->checkpoint, "the checkpoint or its run folder")
      ->type_name("FILE|RUN_DIR")
      ->required();
  CLI::Option* scene =
      c->add_option("--scene", o->scene, "a scene's first observation")->type_name("FILE");
  CLI::Option* capture =
      c->add_option("--capture", o->capture, "a capture folder (with --scene: its workspace)")
          ->type_name("DIR");
  c->add_option("--demo", o->demo, "the first step of a demonstration")
      ->type_name("FILE")
      ->excludes(scene)
      ->excludes(capture);
  c->add_option("--png", o->png, "the heatmaps picture")->type_name("OUT")->required();
  c->add_option("--actions", o->actions, "the action in the sim --actions format")
      ->type_name("OUT.json");
  add_seed(c, &o->seed, "seed of the scene's rendering (default 0)");
  add_threads(c, &o->threads);
  return {c, [o] { return infer(*o); }};
}

namespace {

struct EvalOptions : Given {
  std::string task, scene, checkpoint, agent = "policy", out;
  std::uint64_t episodes = 50, seed = 0, threads = 1;
  bool json = false;
};

int eval(const EvalOptions& a) {
  const std::uint64_t episodes = a.has("--episodes") ? a.episodes : a.has("--scene") ? 1 : 50;
  const std::uint64_t seed = a.seed, threads = a.threads;
  const std::string& agent = a.agent;
  if (!a.has("--task") && !a.has("--scene")) usage_error("--task or --scene", "one is required");
  if (!a.has("--checkpoint") && !a.has("--agent"))
    usage_error("--checkpoint or --agent", "one is required");
  return guarded("eval", [&] {
    std::unique_ptr<ink::Policy> policy;
    ink::Agent ag;
    if (a.has("--checkpoint")) {
      policy = std::make_unique<ink::Policy>(
          ink::load_policy(a.checkpoint, static_cast<int>(std::max<std::uint64_t>(1, threads))));
      ag = ink::policy_agent(*policy);
      // Another task's test episodes are a fair experiment, but never by accident.
      const std::string trained = ink::load_checkpoint_header(a.checkpoint).task;
      if (a.has("--task") && !trained.empty() && trained != a.task)
        std::fprintf(stderr, "inkctl eval: note: %s was trained on %s demonstrations, not %s\n",
                     a.checkpoint.c_str(), trained.c_str(), a.task.c_str());
    } else {
      ag = agent == "oracle" ? ink::oracle_agent() : ink::random_agent(seed);
    }
    ink::Environment env;
    ink::EvalReport r;
    if (a.has("--scene")) {
      const std::string file = a.scene;
      ink::Scene scene;
      try {
        scene = ink::load_scene(file);
      } catch (const ink::SceneError& e) {
        for (const auto& is : e.issues())
          std::fprintf(stderr, "%s:%s: %s\n", file.c_str(), is.field.c_str(), is.reason.c_str());
        return static_cast<int>(kInputError);
      }
      const std::string name = std::filesystem::path(file).stem().string();
      if (agent == "noop") {
        r.task = name;
        r.agent = agent;
        for (std::uint64_t i = 0; i < episodes; ++i)
          r.episodes.push_back(ink::noop_episode(scene, seed + i));
        r.mean = r.episodes[0].reward;  // every no-op episode of one scene is the same
        r.success_rate = r.episodes[0].success;
      } else {
        r = ink::evaluate_scene(env, scene, name, static_cast<int>(episodes), seed, ag, agent,
                                print_progress);
        end_progress();
      }
    } else if (agent == "noop") {
      r = ink::evaluate_noop(a.task, static_cast<int>(episodes), seed);
    } else {
      r = ink::evaluate(env, a.task, static_cast<int>(episodes), seed, ag, agent, print_progress);
      end_progress();
    }
    if (a.has("--out")) ink::write_file_atomic(a.out, r.to_json().dump(2) + "\n");
    if (a.json) {
      std::cout << r.to_json().dump(2) << "\n";
      return static_cast<int>(kOk);
    }
    for (const auto& e : r.episodes)
      std::printf("seed %llu: reward %.4f (A %.3f, B %.3f)%s, %d pick and %d place failures\n",
                  static_cast<unsigned long long>(e.seed), e.reward, e.reward_a, e.reward_b,
                  e.success ? ", both drawn" : "", e.pick_failures, e.place_failures);
    if (a.has("--scene"))  // one layout: what the agent did, step by step
      for (const auto& e : r.episodes)
        for (std::size_t k = 0; k < e.step_log.size(); ++k) {
          const ink::EvalStep& st = e.step_log[k];
          std::printf(
              "  seed %llu step %zu: pick (%.3f, %.3f, %.2f) %s, place (%.3f, %.3f, %.2f) %s\n",
              static_cast<unsigned long long>(e.seed), k + 1, st.action.pick.x, st.action.pick.y,
              st.action.pick.yaw, ink::to_string(st.pick), st.action.place.x, st.action.place.y,
              st.action.place.yaw, ink::to_string(st.place));
        }
    // One episode has no standard error: its reward alone, not "+- 0".
    char reward[96];
    if (r.episodes.size() == 1)
      std::snprintf(reward, sizeof reward, "reward %.4f over 1 episode", r.mean);
    else
      std::snprintf(reward, sizeof reward,
                    "mean reward %.4f +- %.4f (standard error) over %zu episodes", r.mean,
                    r.std_error, r.episodes.size());
    std::printf("%s %s: %s, success rate %.0f%%, %d pick and %d place failures\n", r.task.c_str(),
                agent.c_str(), reward, 100 * r.success_rate, r.pick_failures, r.place_failures);
    return static_cast<int>(kOk);
  });
}

}  // namespace

Command add_eval(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* c = add_command(
      app, "eval", "average reward of a policy on unseen test episodes",
      "Runs M (default 50) unseen test episodes (test seeds 2 (S + i) + 1) of task T\n"
      "with the policy's actions executed by pick-and-place and circuits drawn by the\n"
      "paper's rule. Prints each episode's reward (per circuit, and whether both were\n"
      "drawn) and failed primitives, the average total reward, its standard error,\n"
      "the success rate (both circuits drawn) and the primitive failures; --out\n"
      "writes them as JSON with every step's pick and place (poses and pixels), the\n"
      "oracle's action for the same step and the primitives' status (--json: the same\n"
      "JSON on stdout instead of the text). --scene: episodes of that one layout (e.g.\n"
      "the paper's real-world scene; default 1 episode, episode i with seed S + i)\n"
      "instead of the task's test scenes. --agent noop: no action, the circuits drawn\n"
      "on the initial scene (the reference a policy must beat); random mostly grasps\n"
      "nothing, so it scores about the same. A checkpoint trained on another task's\n"
      "demonstrations is evaluated as asked, with a note on stderr.\n"
      "exit: 0 ok, 2 usage, 3 bad checkpoint file");
  o->cmd = c;
  CLI::Option* task = add_task(c, &o->task, "T: the task's unseen test episodes");
  c->add_option("--scene", o->scene, "episodes of this one layout")
      ->type_name("FILE")
      ->excludes(task);
  CLI::Option* checkpoint =
      c->add_option("--checkpoint", o->checkpoint, "the checkpoint or its run folder")
          ->type_name("FILE|RUN_DIR");
  c->add_option("--agent", o->agent, "oracle, random or noop instead of a policy")
      ->check(one_of({"oracle", "random", "noop"}))
      ->excludes(checkpoint);
  c->add_option("--episodes", o->episodes, "episodes (default 50, with --scene 1)")
      ->type_name("M")
      ->check(upto("episodes", 1));
  add_seed(c, &o->seed, "S: base seed (default 0)");
  add_threads(c, &o->threads);
  c->add_option("--out", o->out, "the report with every step")->type_name("FILE.json");
  c->add_flag("--json", o->json, "machine-readable result on stdout");
  return {c, [o] { return eval(*o); }};
}

namespace {

struct TableCommandOptions {
  std::string out, profile = "quick", tasks, demos;
  std::uint64_t seed = 0, threads = 1;
  bool no_references = false, write_only = false;
};

int table(const TableCommandOptions& a) {
  ink::TableOptions o;
  o.profile = ink::learning_profile(a.profile);
  o.out_dir = a.out;
  o.seed = a.seed;
  o.threads = static_cast<int>(std::max<std::uint64_t>(1, a.threads));
  o.references = !a.no_references;
  if (!a.tasks.empty()) o.tasks = split_list(a.tasks);  // checked when parsed
  if (!a.demos.empty())
    for (const auto& d : split_list(a.demos)) o.demos.push_back(std::stoi(d));
  return guarded("table", [&] {
    const bool done = a.write_only || ink::run_paper_table(o, print_progress);
    if (!a.write_only) end_progress();
    ink::write_paper_table(o);
    std::printf("%s", ink::read_file(o.out_dir + "/table.md", 1 << 20).c_str());
    return static_cast<int>(done ? kOk : kFailed);
  });
}

}  // namespace

Command add_table(CLI::App& app) {
  auto o = std::make_shared<TableCommandOptions>();
  CLI::App* c = add_command(
      app, "table", "the paper's results table: demos, training, evaluation",
      "For every task and number of demonstrations: generates demonstrations, trains,\n"
      "evaluates; adds the oracle, no-op (no action) and random-policy rows; writes\n"
      "DIR/table.md and DIR/table.csv beside the paper's numbers, with each cell's\n"
      "success rate (both circuits drawn) and normalised gain (learned - noop) /\n"
      "(oracle - noop). Test episodes per cell: paper 100, quick 50. Resumable: finished cells\n"
      "(DIR/cells/*.json) are skipped, interrupted training resumes from\n"
      "DIR/runs/*/checkpoint.inkckpt, demonstrations from DIR/demos/. Default profile:\n"
      "quick (docs/learning.md); set OMP_WAIT_POLICY=PASSIVE on a shared machine.\n"
      "--write-only: run nothing, only rewrite the table from the finished cells (the\n"
      "others shown as -), e.g. while another run fills the table.\n"
      "A cell or interrupted run made with other settings (profile, iterations, test\n"
      "episodes) is an error naming its file, never skipped as done.\n"
      "exit: 0 table complete, 1 interrupted, 2 usage, 3 bad file");
  c->add_option("--out", o->out, "the table folder")->type_name("DIR")->required();
  c->add_option("--profile", o->profile, "quick (default) or paper")
      ->check(one_of(profile_names()));
  c->add_option("--tasks", o->tasks, "the tasks (default all seven)")
      ->type_name("T1,T2,..")
      ->check(list_of(one_of(ink::paper_task_names())));
  c->add_option("--demos", o->demos, "demonstrations per cell (default: the profile's)")
      ->type_name("1,10,100")
      ->check(list_of(whole(1, 100000)));
  add_seed(c, &o->seed, "S: base seed (default 0)");
  add_threads(c, &o->threads);
  c->add_flag("--no-references", o->no_references, "no oracle, no-op and random rows");
  c->add_flag("--write-only", o->write_only, "run nothing, rewrite the table from finished cells");
  return {c, [o] { return table(*o); }};
}

}  // namespace inkctl
