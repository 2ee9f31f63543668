// inkctl demos / train / infer / eval / table: Transporter learning on the simulated rig.
// Wiring only: the work is in core/learning.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "app/inkctl/cli_args.h"
#include "app/inkctl/commands.h"
#include "core/learning/evaluator.h"
#include "core/learning/heatmap_image.h"
#include "core/learning/paper_table.h"
#include "core/learning/trainer.h"
#include "core/perception/heightmap_fusion.h"
#include "core/perception/rgbd_capture.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace inkctl {
namespace {

/// --name value options of one command; flags are options whose value is "1".
struct Args {
  std::map<std::string, std::string> v;
  bool has(const std::string& k) const { return v.count(k) > 0; }
  std::string str(const std::string& k, const std::string& d = "") const {
    auto it = v.find(k);
    return it == v.end() ? d : it->second;
  }
};

/// Parses argv against the allowed options (`flags` take no value). Prints and returns false
/// on an unknown option or a missing value.
bool parse(const char* cmd, int argc, char** argv, const std::vector<std::string>& options,
           const std::vector<std::string>& flags, Args* out) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
      out->v[a] = "1";
    } else if (std::find(options.begin(), options.end(), a) != options.end()) {
      if (i + 1 >= argc)
        return std::fprintf(stderr, "inkctl %s: %s needs a value\n", cmd, a.c_str()), false;
      out->v[a] = argv[++i];
    } else {
      return std::fprintf(stderr, "inkctl %s: unexpected argument %s (see --help)\n", cmd,
                          a.c_str()),
             false;
    }
  }
  return true;
}

/// Unsigned integer option; false (after a message) when it is not one.
bool number(const char* cmd, const Args& a, const std::string& k, std::uint64_t* out) {
  if (!a.has(k)) return true;
  const std::string s = a.str(k);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno || !end || *end || s.empty() || s[0] == '-')
    return std::fprintf(stderr, "inkctl %s: %s: not a number: %s\n", cmd, k.c_str(), s.c_str()),
           false;
  *out = v;
  return true;
}

bool known_task(const char* cmd, const std::string& t) {
  for (const auto& n : ink::paper_task_names())
    if (n == t) return true;
  std::fprintf(stderr, "inkctl %s: --task: unknown task %s (one of:", cmd, t.c_str());
  for (const auto& n : ink::paper_task_names()) std::fprintf(stderr, " %s", n.c_str());
  std::fprintf(stderr, ")\n");
  return false;
}

/// Progress on stderr: on a terminal one line redrawn in place (a bar, the message, the time
/// left by the fraction done); otherwise (a log file) a newline-terminated line at most every
/// 5 s and at the end, so a redirected run stays readable line by line.
void print_progress(double fraction, const std::string& what) {
  using clock = std::chrono::steady_clock;
  static const bool tty = isatty(fileno(stderr));
  static const clock::time_point start = clock::now();
  static clock::time_point last{};
  const clock::time_point now = clock::now();
  const bool end = fraction >= 1.0;
  if (tty) {
    const int width = 20, filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
    const double secs = std::chrono::duration<double>(now - start).count();
    char eta[32] = "";
    if (fraction > 0.01 && !end)
      std::snprintf(eta, sizeof eta, " ETA %.0f s", secs * (1 - fraction) / fraction);
    std::fprintf(stderr, "\r[%s%s] %3.0f%% %-90.90s%s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), 100 * fraction, what.c_str(), eta);
  } else {
    if (!end && now - last < std::chrono::seconds(5)) return;
    std::fprintf(stderr, "%3.0f%% %s\n", 100 * fraction, what.c_str());
  }
  last = now;
  std::fflush(stderr);
}

/// Ends the progress line on a terminal (a log already ends each line).
void end_progress() {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "\n");
}

/// Runs `body`, mapping file errors to exit 3 and other exceptions to exit 1.
template <typename F>
int guarded(const char* cmd, F body) {
  try {
    return body();
  } catch (const ink::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inkctl %s: %s\n", cmd, e.what());
    return kFailed;
  }
}

}  // namespace

int cmd_demos(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl demos --task T --n N --out DIR [--seed S] [--threshold R]\n"
                 "       inkctl demos --stats DIR   (colour and height statistics of DIR/*/)\n"
                 "Runs oracle episodes of task T (train seeds 2 (S + i), i = 0, 1, ...) in the\n"
                 "simulation and keeps those whose final reward reaches R (default 0.9) until N\n"
                 "are kept: DIR/T/episode_<seed>.inkdemo (format: docs/learning.md) and\n"
                 "DIR/T/demos.json (accepted and rejected seeds). Rerunning resumes.\n"
                 "exit: 0 N episodes kept, 1 fewer (too many rejected), 2 usage, 3 bad file\n");
    return argc < 2 ? kUsage : kOk;
  }
  Args a;
  if (!parse("demos", argc, argv, {"--task", "--n", "--out", "--seed", "--threshold", "--stats"},
             {}, &a))
    return kUsage;
  if (a.has("--stats"))
    return guarded("demos", [&] {
      ink::DemoStatistics sums;
      for (const auto& e : std::filesystem::directory_iterator(a.str("--stats")))
        if (e.is_directory())
          ink::accumulate_statistics(ink::DemoDataset::load(e.path().string()), &sums);
      const ink::DemoStatistics s = ink::finish_statistics(sums);
      std::printf(
          "pixels %lld: colour mean %.4f std %.4f (c / 255), height mean %.5f m std %.5f m\n",
          s.pixels, s.color_mean, s.color_std, s.height_mean, s.height_std);
      return static_cast<int>(kOk);
    });
  std::uint64_t n = 0, seed = 0;
  if (!number("demos", a, "--n", &n) || !number("demos", a, "--seed", &seed)) return kUsage;
  if (!a.has("--task") || !a.has("--n") || !a.has("--out") || n == 0)
    return std::fprintf(stderr, "inkctl demos: --task, --n (>= 1) and --out are required\n"),
           kUsage;
  if (!known_task("demos", a.str("--task"))) return kUsage;
  ink::DemoOptions o;
  o.task = a.str("--task");
  o.episodes = static_cast<int>(n);
  o.seed = seed;
  if (a.has("--threshold")) {
    char* end = nullptr;
    o.threshold = std::strtod(a.str("--threshold").c_str(), &end);
    if (!end || *end)
      return std::fprintf(stderr, "inkctl demos: --threshold: not a number\n"), kUsage;
  }
  return guarded("demos", [&] {
    ink::Environment env;
    const auto t0 = std::chrono::steady_clock::now();
    const ink::DemoReport r = ink::generate_demos(env, o, a.str("--out"), print_progress);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    end_progress();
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

int cmd_train(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl train --data DIR --out CKPT_DIR [--demos N] [--iters I]\n"
                 "                    [--profile paper|quick] [--seed S] [--threads T]\n"
                 "                    [--checkpoint-every K] [--augment ravens|uniform|none]\n"
                 "                    [--init glorot|torch] [--labels canonical|raw]\n"
                 "                    [--snapshots I1,I2,..] [--resume [--extend-to I]]\n"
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
                 "(--no-augment is the same). --init: glorot (default: Glorot-uniform weights,\n"
                 "zero biases, transport logits scaled by 1 / sqrt(crop^2 x 3)) or torch\n"
                 "(LibTorch's default, unscaled: the earlier default). --labels: canonical\n"
                 "(default: one rotation bin for turns that map a symmetric object onto\n"
                 "itself) or raw (the oracle's bin). All recorded in the checkpoint.\n"
                 "--snapshots: keep a copy of the checkpoint at these iterations as\n"
                 "CKPT_DIR/snapshot_<I>.inkckpt (evaluate one run at several budgets).\n"
                 "--extend-to I (with --resume): continue a finished or interrupted run to I\n"
                 "iterations; it reaches what a run started with --iters I reaches.\n"
                 "--threads: default the CPUs this process may use.\n"
                 "exit: 0 trained, 2 usage, 3 bad demonstration or checkpoint file\n");
    return argc < 2 ? kUsage : kOk;
  }
  Args a;
  if (!parse("train", argc, argv,
             {"--data", "--out", "--demos", "--iters", "--profile", "--seed", "--threads",
              "--checkpoint-every", "--augment", "--init", "--labels", "--snapshots", "--extend-to"},
             {"--resume", "--no-augment"}, &a))
    return kUsage;
  std::uint64_t demos = 0, iters = 0, seed = 0, every = 100;
  std::uint64_t threads = static_cast<std::uint64_t>(ink::default_threads());
  if (!number("train", a, "--demos", &demos) || !number("train", a, "--iters", &iters) ||
      !number("train", a, "--seed", &seed) || !number("train", a, "--threads", &threads) ||
      !number("train", a, "--checkpoint-every", &every))
    return kUsage;
  if (!a.has("--data") || !a.has("--out"))
    return std::fprintf(stderr, "inkctl train: --data and --out are required\n"), kUsage;
  const std::string profile = a.str("--profile", "paper");
  if (!ink::is_learning_profile(profile))
    return std::fprintf(stderr, "inkctl train: --profile: expected paper or quick\n"), kUsage;
  if (threads < 1) return std::fprintf(stderr, "inkctl train: --threads must be >= 1\n"), kUsage;
  ink::AugmentKind augment_kind = ink::AugmentKind::Ravens;
  if (a.has("--augment") && !ink::parse_augment_kind(a.str("--augment"), &augment_kind))
    return std::fprintf(stderr, "inkctl train: --augment: expected ravens, uniform or none: %s\n",
                        a.str("--augment").c_str()),
           kUsage;
  if (a.has("--no-augment")) {
    if (a.has("--augment") && augment_kind != ink::AugmentKind::None)
      return std::fprintf(stderr, "inkctl train: --no-augment contradicts --augment %s\n",
                          a.str("--augment").c_str()),
             kUsage;
    augment_kind = ink::AugmentKind::None;
  }
  ink::WeightInit init = ink::WeightInit::Glorot;
  if (a.has("--init") && !ink::parse_weight_init(a.str("--init"), &init))
    return std::fprintf(stderr, "inkctl train: --init: expected glorot or torch: %s\n",
                        a.str("--init").c_str()),
           kUsage;
  const std::string labels = a.str("--labels", "canonical");
  if (labels != "canonical" && labels != "raw")
    return std::fprintf(stderr, "inkctl train: --labels: expected canonical or raw: %s\n",
                        labels.c_str()),
           kUsage;
  std::vector<int> snapshots;
  if (a.has("--snapshots")) {
    const std::string v = a.str("--snapshots");
    std::size_t p = 0;
    while (p <= v.size()) {
      const std::size_t q = v.find(',', p);
      const std::string tok = v.substr(p, q == std::string::npos ? std::string::npos : q - p);
      char* end = nullptr;
      const long n = std::strtol(tok.c_str(), &end, 10);
      if (tok.empty() || !end || *end || n < 1)
        return std::fprintf(stderr,
                            "inkctl train: --snapshots: expected iterations like 1000,2000,5000\n"),
               kUsage;
      snapshots.push_back(static_cast<int>(n));
      if (q == std::string::npos) break;
      p = q + 1;
    }
  }
  std::uint64_t extend_to = 0;
  if (!number("train", a, "--extend-to", &extend_to)) return kUsage;
  if (a.has("--extend-to") && (!a.has("--resume") || extend_to < 1))
    return std::fprintf(stderr, "inkctl train: --extend-to needs --resume and a positive count\n"),
           kUsage;
  return guarded("train", [&] {
    const std::string data = ink::demo_task_dir(a.str("--data"));
    const ink::DemoDataset ds = ink::DemoDataset::load(data, static_cast<int>(demos));
    if (ds.size() == 0) throw ink::Error(data, "", "no demonstrations");
    const std::string out = a.str("--out");
    if (!a.has("--resume") && ink::Trainer::has_checkpoint(out))
      return std::fprintf(stderr,
                          "inkctl train: %s already holds a run (use --resume or another --out)\n",
                          out.c_str()),
             static_cast<int>(kUsage);
    const ink::LearningProfile p = ink::learning_profile(profile);
    ink::TrainConfig tc;
    tc.policy = p.policy;
    tc.policy.threads = static_cast<int>(threads);
    tc.policy.seed = seed;
    tc.iterations = iters ? static_cast<int>(iters) : p.iterations;
    tc.checkpoint_every = static_cast<int>(every);
    tc.seed = seed;
    tc.augmentation.kind = augment_kind;
    tc.policy.init = init;
    tc.canonical_bins = labels == "canonical";
    tc.profile = profile;
    tc.snapshots = snapshots;
    ink::Trainer t = a.has("--resume") ? ink::Trainer::resume(ds, out, static_cast<int>(threads))
                                       : ink::Trainer(tc, ds, out);
    if (a.has("--resume")) {
      // A resumed run continues as it was started: settings given again must agree.
      const ink::TrainConfig& c = t.config();
      std::string clash;
      if (a.has("--profile") && profile != c.profile)
        clash = "profile " + c.profile + ", not " + profile;
      else if (a.has("--iters") && tc.iterations != c.iterations)
        clash = std::to_string(c.iterations) + " iterations, not " + std::to_string(tc.iterations);
      else if (a.has("--seed") && seed != c.seed)
        clash = "seed " + std::to_string(c.seed) + ", not " + std::to_string(seed);
      else if ((a.has("--augment") || a.has("--no-augment")) &&
               augment_kind != c.augmentation.kind)
        clash = std::string("--augment ") + ink::to_string(c.augmentation.kind) + ", not " +
                ink::to_string(augment_kind);
      else if (a.has("--init") && init != c.policy.init)
        clash = std::string("--init ") + ink::to_string(c.policy.init) + ", not " +
                ink::to_string(init);
      else if (a.has("--labels") && (labels == "canonical") != c.canonical_bins)
        clash = std::string("--labels ") + (c.canonical_bins ? "canonical" : "raw") + ", not " +
                labels;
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

namespace {

nlohmann::json action_json(const ink::Action& a) {
  auto pose = [](const ink::Pose2& p) {
    return nlohmann::json{{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
  };
  return {{"pick", pose(a.pick)}, {"place", pose(a.place)}};
}

}  // namespace

int cmd_infer(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl infer --checkpoint FILE|RUN_DIR\n"
                 "                    (--scene FILE | --demo FILE | --capture DIR) --png OUT\n"
                 "                    [--actions OUT.json] [--seed S] [--threads T]\n"
                 "Runs the policy on the observation of a scene (rendered and fused like the\n"
                 "simulation's first observation), on the first step of a demonstration file, or\n"
                 "on a capture folder (real or simulated RGB-D frames with their intrinsics and\n"
                 "poses, docs/simulation.md), fused into the heightmap over the workspace of\n"
                 "--scene when given, else the default 0.8 x 0.6 m one.\n"
                 "OUT: pick heatmap over the colormap (argmax marked), the k place heatmaps below\n"
                 "as small multiples (+y up). The action goes to stdout and to --actions in the\n"
                 "`inkctl sim --actions` format.\n"
                 "exit: 0 ok, 2 usage, 3 bad checkpoint, scene or demonstration file\n");
    return argc < 2 ? kUsage : kOk;
  }
  Args a;
  if (!parse("infer", argc, argv,
             {"--checkpoint", "--scene", "--demo", "--capture", "--png", "--actions", "--seed",
              "--threads"},
             {}, &a))
    return kUsage;
  std::uint64_t seed = 0, threads = static_cast<std::uint64_t>(ink::default_threads());
  if (!number("infer", a, "--seed", &seed) || !number("infer", a, "--threads", &threads))
    return kUsage;
  const int sources = a.has("--demo") + a.has("--capture") + (a.has("--scene") && !a.has("--capture"));
  if (!a.has("--checkpoint") || !a.has("--png") || sources != 1)
    return std::fprintf(stderr,
                        "inkctl infer: --checkpoint, --png and one of --scene, --demo, --capture "
                        "are required\n"),
           kUsage;
  return guarded("infer", [&] {
    const ink::Policy policy = ink::load_policy(
        a.str("--checkpoint"), static_cast<int>(std::max<std::uint64_t>(1, threads)));
    ink::FusedHeightmap obs;
    if (a.has("--demo")) {
      obs = ink::load_demo(a.str("--demo")).steps.at(0).observation;
    } else if (a.has("--capture")) {
      ink::Workspace ws;
      if (a.has("--scene")) {
        try {
          ws = ink::load_scene(a.str("--scene")).workspace;
        } catch (const ink::SceneError& e) {
          for (const auto& is : e.issues())
            std::fprintf(stderr, "%s:%s: %s\n", a.str("--scene").c_str(), is.field.c_str(),
                         is.reason.c_str());
          return static_cast<int>(kInputError);
        }
      }
      const ink::RgbdCapture cap = ink::load_capture(a.str("--capture"));
      obs = ink::HeightmapFusion(cap.cameras, ws).fuse(cap.images);
    } else {
      ink::Scene scene;
      try {
        scene = ink::load_scene(a.str("--scene"));
      } catch (const ink::SceneError& e) {
        for (const auto& is : e.issues())
          std::fprintf(stderr, "%s:%s: %s\n", a.str("--scene").c_str(), is.field.c_str(),
                       is.reason.c_str());
        return static_cast<int>(kInputError);
      }
      ink::Environment env;
      obs = env.reset(scene, seed).heightmap;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ink::PolicyOutput out = policy.act(obs);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ink::write_heatmaps_png(a.str("--png"), obs, out);
    nlohmann::json j = {{"actions", nlohmann::json::array({action_json(out.action)})},
                        {"pick_pixel", {out.pick_pixel.col, out.pick_pixel.row}},
                        {"place_pixel", {out.place_pixel.col, out.place_pixel.row}},
                        {"place_bin", out.place_bin},
                        {"seconds", s}};
    if (a.has("--actions")) ink::write_file_atomic(a.str("--actions"), j.dump(2) + "\n");
    std::printf("%s\n", j.dump(2).c_str());
    return static_cast<int>(kOk);
  });
}

int cmd_eval(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: inkctl eval (--task T | --scene FILE)\n"
                 "                   (--checkpoint FILE|RUN_DIR | --agent oracle|random|noop)\n"
                 "                   [--episodes M] [--seed S] [--threads T] [--out FILE.json]\n"
                 "--scene: episodes of that one layout (e.g. the paper's real-world scene;\n"
                 "default 1 episode, episode i with seed S + i) instead of the task's test\n"
                 "scenes.\n"
                 "Runs M (default 50) unseen test episodes (test seeds 2 (S + i) + 1) of task T\n"
                 "with the policy's actions executed by pick-and-place and circuits drawn by the\n"
                 "paper's rule. Prints each episode's reward (per circuit, and whether both were\n"
                 "drawn) and failed primitives, the average total reward, its standard error,\n"
                 "the success rate (both circuits drawn) and the primitive failures; --out\n"
                 "writes them as JSON with every step's pick and place (poses and pixels), the\n"
                 "oracle's action for the same step and the primitives' status. --agent noop:\n"
                 "no action, the circuits drawn on the initial scene (the reference a policy\n"
                 "must beat); random mostly grasps nothing, so it scores about the same.\n"
                 "--checkpoint takes the file or its run folder.\n"
                 "--threads: default the CPUs this process may use.\n"
                 "exit: 0 ok, 2 usage, 3 bad checkpoint file\n");
    return argc < 2 ? kUsage : kOk;
  }
  Args a;
  if (!parse("eval", argc, argv,
             {"--task", "--scene", "--checkpoint", "--agent", "--episodes", "--seed", "--threads",
              "--out"},
             {}, &a))
    return kUsage;
  std::uint64_t episodes = a.has("--scene") ? 1 : 50, seed = 0;
  std::uint64_t threads = static_cast<std::uint64_t>(ink::default_threads());
  if (!number("eval", a, "--episodes", &episodes) || !number("eval", a, "--seed", &seed) ||
      !number("eval", a, "--threads", &threads))
    return kUsage;
  if (a.has("--task") == a.has("--scene") || a.has("--checkpoint") == a.has("--agent") ||
      episodes == 0)
    return std::fprintf(stderr,
                        "inkctl eval: one of --task, --scene and one of --checkpoint, --agent are "
                        "required\n"),
           kUsage;
  if (a.has("--task") && !known_task("eval", a.str("--task"))) return kUsage;
  const std::string agent = a.str("--agent", "policy");
  if (a.has("--agent") && agent != "oracle" && agent != "random" && agent != "noop")
    return std::fprintf(stderr, "inkctl eval: --agent: expected oracle, random or noop\n"),
           kUsage;
  return guarded("eval", [&] {
    std::unique_ptr<ink::Policy> policy;
    ink::Agent ag;
    if (a.has("--checkpoint")) {
      policy = std::make_unique<ink::Policy>(ink::load_policy(
          a.str("--checkpoint"), static_cast<int>(std::max<std::uint64_t>(1, threads))));
      ag = ink::policy_agent(*policy);
    } else {
      ag = agent == "oracle" ? ink::oracle_agent() : ink::random_agent(seed);
    }
    ink::Environment env;
    ink::EvalReport r;
    if (a.has("--scene")) {
      const std::string file = a.str("--scene");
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
      r = ink::evaluate_noop(a.str("--task"), static_cast<int>(episodes), seed);
    } else {
      r = ink::evaluate(env, a.str("--task"), static_cast<int>(episodes), seed, ag, agent,
                        print_progress);
      end_progress();
    }
    for (const auto& e : r.episodes)
      std::printf("seed %llu: reward %.4f (A %.3f, B %.3f)%s, %d pick and %d place failures\n",
                  static_cast<unsigned long long>(e.seed), e.reward, e.reward_a, e.reward_b,
                  e.success ? ", both drawn" : "", e.pick_failures, e.place_failures);
    if (a.has("--scene"))  // one layout: what the agent did, step by step
      for (const auto& e : r.episodes)
        for (std::size_t k = 0; k < e.step_log.size(); ++k) {
          const ink::EvalStep& st = e.step_log[k];
          std::printf("  seed %llu step %zu: pick (%.3f, %.3f, %.2f) %s, place (%.3f, %.3f, %.2f) %s\n",
                      static_cast<unsigned long long>(e.seed), k + 1, st.action.pick.x,
                      st.action.pick.y, st.action.pick.yaw, ink::to_string(st.pick),
                      st.action.place.x, st.action.place.y, st.action.place.yaw,
                      ink::to_string(st.place));
        }
    std::printf(
        "%s %s: mean reward %.4f +- %.4f (standard error) over %zu episodes, success rate "
        "%.0f%%, %d pick and %d place failures\n",
        r.task.c_str(), agent.c_str(), r.mean, r.std_error, r.episodes.size(),
        100 * r.success_rate, r.pick_failures, r.place_failures);
    if (a.has("--out")) ink::write_file_atomic(a.str("--out"), r.to_json().dump(2) + "\n");
    return static_cast<int>(kOk);
  });
}

int cmd_table(int argc, char** argv) {
  if (wants_help(argc, argv) || argc < 2) {
    std::fprintf(
        argc < 2 ? stderr : stdout,
        "usage: inkctl table --out DIR [--profile quick|paper] [--tasks T1,T2,..]\n"
        "                    [--demos 1,10,100] [--seed S] [--threads T] [--no-references]\n"
        "                    [--write-only]\n"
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
        "--threads: default the CPUs this process may use.\n"
        "exit: 0 table complete, 1 interrupted, 2 usage, 3 bad file\n");
    return argc < 2 ? kUsage : kOk;
  }
  Args a;
  if (!parse("table", argc, argv,
             {"--out", "--profile", "--tasks", "--demos", "--seed", "--threads"},
             {"--no-references", "--write-only"}, &a))
    return kUsage;
  std::uint64_t seed = 0, threads = static_cast<std::uint64_t>(ink::default_threads());
  if (!number("table", a, "--seed", &seed) || !number("table", a, "--threads", &threads))
    return kUsage;
  if (!a.has("--out")) return std::fprintf(stderr, "inkctl table: --out is required\n"), kUsage;
  if (!ink::is_learning_profile(a.str("--profile", "quick")))
    return std::fprintf(stderr, "inkctl table: --profile: expected paper or quick\n"), kUsage;
  ink::TableOptions o;
  o.profile = ink::learning_profile(a.str("--profile", "quick"));
  o.out_dir = a.str("--out");
  o.seed = seed;
  o.threads = static_cast<int>(std::max<std::uint64_t>(1, threads));
  o.references = !a.has("--no-references");
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::size_t p = 0;
    while (p <= s.size()) {
      const std::size_t q = s.find(',', p);
      out.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
      if (q == std::string::npos) break;
      p = q + 1;
    }
    return out;
  };
  if (a.has("--tasks"))
    for (const auto& t : split(a.str("--tasks"))) {
      if (!known_task("table", t)) return kUsage;
      o.tasks.push_back(t);
    }
  if (a.has("--demos"))
    for (const auto& d : split(a.str("--demos"))) {
      char* end = nullptr;
      const long n = std::strtol(d.c_str(), &end, 10);
      if (d.empty() || !end || *end || n < 1)
        return std::fprintf(stderr, "inkctl table: --demos: expected numbers like 1,10,100\n"),
               kUsage;
      o.demos.push_back(static_cast<int>(n));
    }
  return guarded("table", [&] {
    const bool done = a.has("--write-only") || ink::run_paper_table(o, print_progress);
    if (!a.has("--write-only")) end_progress();
    ink::write_paper_table(o);
    std::printf("%s", ink::read_file(o.out_dir + "/table.md", 1 << 20).c_str());
    return static_cast<int>(done ? kOk : kFailed);
  });
}

}  // namespace inkctl
