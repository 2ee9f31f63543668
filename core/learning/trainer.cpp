#include "core/learning/trainer.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include <zlib.h>

#include "core/learning/binary_file.h"
#include "core/util/atomic_file.h"
#include "core/util/csv_file.h"
#include "core/util/error.h"
#include "core/util/version.h"

namespace ink {
namespace {

constexpr char kMagic[8] = {'I', 'N', 'K', 'C', 'K', 'P', 'T', '\n'};

using binfile::get;
using binfile::put;

const std::set<std::string> kKnown = {
    "format", "version", "iteration", "iterations",    "rng_state", "seed",   "augment",
    "augmentation", "labels", "checkpoint_every", "policy", "demos", "profile", "task",
    "weights_crc32", "inkstudio", "snapshots"};

nlohmann::json augmentation_json(const Augmentation& a) {
  return {{"kind", to_string(a.kind)},
          {"fill", to_string(a.fill)},
          {"rotation_sigma", a.rotation_sigma},
          {"shift_sigma", a.shift_sigma},
          {"max_shift_px", a.max_shift_px}};
}

Augmentation augmentation_from_json(const nlohmann::json& j, const std::string& path) {
  Augmentation a;
  if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string() ||
      !parse_augment_kind(j["kind"].get<std::string>(), &a.kind))
    throw Error(path, "augmentation.kind", "expected none, uniform or ravens");
  for (auto [k, dst] : {std::pair<const char*, double*>{"rotation_sigma", &a.rotation_sigma},
                        {"shift_sigma", &a.shift_sigma}}) {
    if (!j.contains(k) || !j[k].is_number() || j[k].get<double>() < 0)
      throw Error(path, std::string("augmentation.") + k, "expected a number >= 0");
    *dst = j[k].get<double>();
  }
  if (!j.contains("max_shift_px") || !j["max_shift_px"].is_number_integer() ||
      j["max_shift_px"].get<int>() < 0)
    throw Error(path, "augmentation.max_shift_px", "expected an integer >= 0");
  a.max_shift_px = j["max_shift_px"].get<int>();
  // Checkpoints made before the fill was a setting were filled with black.
  a.fill = AugmentFill::Black;
  if (j.contains("fill") &&
      (!j["fill"].is_string() || !parse_augment_fill(j["fill"].get<std::string>(), &a.fill)))
    throw Error(path, "augmentation.fill", "expected black or median");
  return a;
}

std::string file_name(const std::string& p) {
  return std::filesystem::path(p).filename().string();
}

constexpr char kLossHeader[] = "iteration,attention_loss,transport_loss,seconds";

std::string loss_csv(const std::vector<LossRow>& rows) {
  std::ostringstream os;
  os << kLossHeader << "\n";
  os.precision(9);
  for (const LossRow& r : rows)
    os << r.iteration << "," << r.attention << "," << r.transport << "," << r.seconds << "\n";
  return os.str();
}

/// The checkpoint's header fields (everything but the weights).
Checkpoint checkpoint_from_header(const nlohmann::json& h, const std::string& path) {
  Checkpoint c;
  auto integer = [&](const char* k) {
    if (!h.contains(k) || !h[k].is_number_unsigned())
      throw Error(path, k, "expected an unsigned integer");
    return h[k].get<std::uint64_t>();
  };
  c.iteration = static_cast<int>(integer("iteration"));
  c.config.iterations = static_cast<int>(integer("iterations"));
  c.rng_state = integer("rng_state");
  c.config.seed = integer("seed");
  c.config.checkpoint_every = static_cast<int>(integer("checkpoint_every"));
  if (!h.contains("augment") || !h["augment"].is_boolean())
    throw Error(path, "augment", "expected true or false");
  // Checkpoints from before the distribution was a setting used the uniform one.
  if (h.contains("augmentation")) {
    c.config.augmentation = augmentation_from_json(h["augmentation"], path);
  } else {
    c.config.augmentation.kind = AugmentKind::Uniform;
    c.config.augmentation.fill = AugmentFill::Black;
  }
  if (!h["augment"].get<bool>()) c.config.augmentation.kind = AugmentKind::None;
  const nlohmann::json labels = h.value("labels", nlohmann::json("raw"));
  if (labels != "raw" && labels != "canonical")
    throw Error(path, "labels", "expected canonical or raw");
  c.config.canonical_bins = labels == "canonical";
  c.config.profile = h.value("profile", "");
  c.config.policy = policy_config_from_json(h.value("policy", nlohmann::json()), path);
  if (!h.contains("demos") || !h["demos"].is_array())
    throw Error(path, "demos", "expected an array of file names");
  for (const auto& d : h["demos"]) {
    if (!d.is_string()) throw Error(path, "demos", "expected file names");
    c.demos.push_back(d.get<std::string>());
  }
  if (h.contains("task") && !h["task"].is_string())
    throw Error(path, "task", "expected a task name");
  c.task = h.value("task", "");
  if (h.contains("snapshots")) {
    if (!h["snapshots"].is_array()) throw Error(path, "snapshots", "expected iteration numbers");
    for (const auto& v : h["snapshots"]) {
      if (!v.is_number_integer() || v.get<int>() < 1)
        throw Error(path, "snapshots", "expected positive iteration numbers");
      c.config.snapshots.push_back(v.get<int>());
    }
  }
  if (c.iteration > c.config.iterations)
    throw Error(path, "iteration", "beyond the run's iterations");
  for (auto it = h.begin(); it != h.end(); ++it)
    if (!kKnown.count(it.key())) c.extra[it.key()] = it.value();
  return c;
}

}  // namespace

nlohmann::json to_json(const PolicyConfig& c) {
  return {{"net", to_string(c.net)},
          {"correlation", to_string(c.correlation)},
          {"rotations", c.rotations},
          {"crop", c.crop},
          {"downsample", c.downsample},
          {"learning_rate", c.learning_rate},
          {"seed", c.seed},
          {"init", to_string(c.init)},
          {"logit_scale", transport_logit_scale(c)},
          {"attention_frame", c.attention_frame}};
}

PolicyConfig policy_config_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw Error(file, "policy", "expected an object");
  PolicyConfig c;
  auto need = [&](const char* k) -> const nlohmann::json& {
    if (!j.contains(k)) throw Error(file, std::string("policy.") + k, "missing");
    return j[k];
  };
  if (!need("net").is_string() || !parse_net_size(j["net"], &c.net))
    throw Error(file, "policy.net", "expected resnet43, light or tiny");
  if (!need("correlation").is_string() || !parse_correlation(j["correlation"], &c.correlation))
    throw Error(file, "policy.correlation", "expected fft or valid");
  for (auto [k, dst] : {std::pair<const char*, int*>{"rotations", &c.rotations},
                        {"crop", &c.crop},
                        {"downsample", &c.downsample}}) {
    if (!need(k).is_number_integer() || j[k].get<int>() < 1)
      throw Error(file, std::string("policy.") + k, "expected a positive integer");
    *dst = j[k].get<int>();
  }
  if (c.crop % 8) throw Error(file, "policy.crop", "must be a multiple of 8");
  if (!need("learning_rate").is_number())
    throw Error(file, "policy.learning_rate", "expected a number");
  c.learning_rate = j["learning_rate"].get<double>();
  if (!need("seed").is_number_unsigned())
    throw Error(file, "policy.seed", "expected an unsigned integer");
  c.seed = j["seed"].get<std::uint64_t>();
  // Checkpoints from before these settings: LibTorch's initialisation, unscaled logits.
  c.init = WeightInit::Torch;
  if (j.contains("init") &&
      (!j["init"].is_string() || !parse_weight_init(j["init"].get<std::string>(), &c.init)))
    throw Error(file, "policy.init", "expected glorot or torch");
  c.attention_frame = false;
  if (j.contains("attention_frame")) {
    if (!j["attention_frame"].is_boolean())
      throw Error(file, "policy.attention_frame", "expected true or false");
    c.attention_frame = j["attention_frame"].get<bool>();
  }
  c.logit_scale = 1.0;
  if (j.contains("logit_scale")) {
    if (!j["logit_scale"].is_number() || !(j["logit_scale"].get<double>() > 0))
      throw Error(file, "policy.logit_scale", "expected a positive number");
    c.logit_scale = j["logit_scale"].get<double>();
  }
  return c;
}

namespace {

std::uint32_t weights_crc(const std::string& w) {
  // zlib's crc32 takes 32-bit lengths: feed it in chunks.
  uLong crc = crc32(0, Z_NULL, 0);
  for (std::size_t at = 0; at < w.size(); at += 1u << 30) {
    const std::size_t n = std::min<std::size_t>(w.size() - at, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(w.data() + at), static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

void save_checkpoint(const std::string& path, const Checkpoint& c) {
  nlohmann::json h = c.extra.is_object() ? c.extra : nlohmann::json::object();
  h["format"] = "inkstudio-checkpoint";
  h["version"] = kCheckpointFormatVersion;
  h["iteration"] = c.iteration;
  h["iterations"] = c.config.iterations;
  h["rng_state"] = c.rng_state;
  h["seed"] = c.config.seed;
  h["augment"] = c.config.augmentation.kind != AugmentKind::None;
  h["augmentation"] = augmentation_json(c.config.augmentation);
  h["labels"] = c.config.canonical_bins ? "canonical" : "raw";
  h["checkpoint_every"] = c.config.checkpoint_every;
  h["profile"] = c.config.profile;
  h["policy"] = to_json(c.config.policy);
  h["demos"] = c.demos;
  if (!c.task.empty()) h["task"] = c.task;
  h["weights_crc32"] = weights_crc(c.weights);
  h["inkstudio"] = version_json();  // the build that wrote it
  if (!c.config.snapshots.empty()) h["snapshots"] = c.config.snapshots;
  std::string out = binfile::begin(kMagic, kCheckpointFormatVersion, h);
  put<std::uint64_t>(&out, c.weights.size());
  out += c.weights;
  write_file_atomic(path, out);
}

std::string checkpoint_path(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec) ? Trainer::checkpoint_file(path) : path;
}

Checkpoint load_checkpoint(const std::string& given) {
  const std::string path = checkpoint_path(given);
  const std::string s = read_file(path, std::size_t(1) << 31);
  const binfile::Header bh = binfile::read_header(s, path, kMagic, kCheckpointFormatVersion,
                                                  "inkstudio-checkpoint", "checkpoint");
  std::size_t pos = bh.payload;
  Checkpoint c = checkpoint_from_header(bh.json, path);
  std::uint64_t wlen = 0;
  if (!get(s, &pos, &wlen) || pos + wlen != s.size())
    throw Error(path, "weights",
                "truncated or trailing bytes (file has " + std::to_string(s.size()) + " bytes)");
  c.weights = s.substr(pos);
  // Checkpoints written before the checksum have none; every newer one must match it.
  if (bh.json.contains("weights_crc32") &&
      bh.json["weights_crc32"] != nlohmann::json(weights_crc(c.weights)))
    throw Error(path, "weights", "corrupt (CRC-32 check failed)");
  return c;
}

Checkpoint load_checkpoint_header(const std::string& given) {
  const std::string path = checkpoint_path(given);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path, "", std::string("cannot open: ") + std::strerror(errno));
  // Magic, version and header length first, then just the header.
  std::string s(16, '\0');
  f.read(s.data(), 16);
  s.resize(static_cast<std::size_t>(f.gcount()));
  std::uint32_t hlen = 0;
  if (s.size() == 16) {
    std::memcpy(&hlen, s.data() + 12, 4);
    std::string h(std::min<std::uint32_t>(hlen, 1u << 24), '\0');
    f.read(h.data(), static_cast<std::streamsize>(h.size()));
    h.resize(static_cast<std::size_t>(f.gcount()));
    s += h;
  }
  const binfile::Header bh = binfile::read_header(s, path, kMagic, kCheckpointFormatVersion,
                                                  "inkstudio-checkpoint", "checkpoint");
  return checkpoint_from_header(bh.json, path);
}

std::vector<LossRow> read_loss_log(const std::string& file) {
  std::vector<LossRow> rows;
  read_csv(file, kLossHeader, [&](const std::vector<std::string>& f, const std::string& where) {
    const double it = csv_number(file, where, "iteration", f[0]);
    LossRow r;
    r.iteration = std::isfinite(it) && std::fabs(it) < 1e9 ? static_cast<int>(it) : 0;
    if (r.iteration != it || r.iteration < 1)
      throw Error(file, where, "iteration: expected a positive integer: " + f[0]);
    if (!rows.empty() && r.iteration <= rows.back().iteration)
      throw Error(
          file, where,
          "iteration " + f[0] + " does not follow " + std::to_string(rows.back().iteration));
    r.attention = csv_number(file, where, "attention_loss", f[1]);
    r.transport = csv_number(file, where, "transport_loss", f[2]);
    r.seconds = csv_number(file, where, "seconds", f[3]);
    rows.push_back(r);
  });
  return rows;
}

std::vector<RunInfo> find_runs(const std::string& dir, int depth) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir, "", "not a folder");
  std::vector<std::string> dirs{dir};
  std::vector<std::string> level{dir};
  for (int d = 0; d < depth; ++d) {
    std::vector<std::string> next;
    for (const std::string& p : level)
      for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_directory(ec)) next.push_back(it->path().string());
    dirs.insert(dirs.end(), next.begin(), next.end());
    level = std::move(next);
  }
  if (ec) throw Error(dir, "", "cannot list: " + ec.message());
  std::sort(dirs.begin() + 1, dirs.end());
  std::vector<RunInfo> runs;
  for (const std::string& d : dirs) {
    RunInfo r;
    r.dir = d;
    r.checkpoint = Trainer::checkpoint_file(d);
    if (!fs::exists(r.checkpoint, ec)) continue;
    try {
      r.header = load_checkpoint_header(r.checkpoint);
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    const std::string log = d + "/loss.csv";
    if (r.error.empty() && fs::exists(log, ec)) {
      try {
        for (const LossRow& l : read_loss_log(log))
          if (l.iteration == r.header.iteration) r.has_loss = true, r.loss = l;
      } catch (const std::exception& e) {
        r.loss_error = e.what();
      }
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

Policy make_policy(const Checkpoint& c, const std::string& file, int threads) {
  PolicyConfig pc = c.config.policy;
  pc.threads = threads;
  Policy p(pc);
  p.load_state(c.weights, file);
  return p;
}

Policy load_policy(const std::string& file, int threads) {
  return make_policy(load_checkpoint(file), checkpoint_path(file), threads);
}

PlaceLabel demo_label(const DemoStep& step, const LearnImage& image, int rotations,
                      bool canonical) {
  PlaceLabel l;
  l.pick = image.pixel_of(step.action.pick.x, step.action.pick.y);
  l.place = image.pixel_of(step.action.place.x, step.action.place.y);
  l.bin = angle_bin(step.action.place.yaw - step.action.pick.yaw, rotations);
  if (canonical && step.symmetry > 1) l.bin %= rotations / std::gcd(step.symmetry, rotations);
  // A pose on the workspace's far edge maps one pixel outside: clamp onto the image.
  for (Pixel* p : {&l.pick, &l.place}) {
    p->col = std::clamp(p->col, 0, image.cols - 1);
    p->row = std::clamp(p->row, 0, image.rows - 1);
  }
  return l;
}

std::string Trainer::checkpoint_file(const std::string& out_dir) {
  return out_dir + "/checkpoint.inkckpt";
}

std::string Trainer::snapshot_file(const std::string& out_dir, int it) {
  return out_dir + "/snapshot_" + std::to_string(it) + ".inkckpt";
}

void Trainer::extend(int iterations, const std::vector<int>& snapshots) {
  if (iterations < iteration_)
    throw std::invalid_argument("Trainer::extend: below the iterations already trained");
  config_.iterations = iterations;
  for (int s : snapshots)
    if (std::find(config_.snapshots.begin(), config_.snapshots.end(), s) == config_.snapshots.end())
      config_.snapshots.push_back(s);
  std::sort(config_.snapshots.begin(), config_.snapshots.end());
}

bool Trainer::has_checkpoint(const std::string& out_dir) {
  return std::filesystem::exists(checkpoint_file(out_dir));
}

Trainer::Trainer(TrainConfig config, const DemoDataset& demos, std::string out_dir)
    : Trainer(config, demos, std::move(out_dir), Policy(config.policy)) {
  rng_ = config_.seed * 0x9E3779B97F4A7C15ull + 1;
}

Trainer::Trainer(TrainConfig config, const DemoDataset& demos, std::string out_dir, Policy policy)
    : config_(std::move(config)),
      demos_(&demos),
      out_dir_(std::move(out_dir)),
      policy_(std::move(policy)) {
  if (demos.size() == 0) throw std::invalid_argument("Trainer: no demonstrations");
}

Trainer Trainer::resume(const DemoDataset& demos, const std::string& out_dir, int threads) {
  const std::string file = checkpoint_file(out_dir);
  Checkpoint c = load_checkpoint(file);
  std::vector<std::string> have;
  for (const auto& f : demos.files()) have.push_back(file_name(f));
  if (have != c.demos)
    throw Error(file, "demos",
                "the checkpoint was trained on " + std::to_string(c.demos.size()) +
                    " other demonstration files than the " + std::to_string(have.size()) +
                    " given");
  c.config.policy.threads = threads;
  Trainer t(c.config, demos, out_dir, make_policy(c, file, threads));
  t.iteration_ = c.iteration;
  t.rng_ = c.rng_state;
  const std::string log = out_dir + "/loss.csv";
  if (std::filesystem::exists(log))
    for (const LossRow& r : read_loss_log(log))
      if (r.iteration <= c.iteration) t.losses_.push_back(r);
  if (!t.losses_.empty()) t.seconds_before_ = t.losses_.back().seconds;
  return t;
}

void Trainer::write_checkpoint() {
  std::filesystem::create_directories(out_dir_);
  Checkpoint c;
  c.config = config_;
  c.iteration = iteration_;
  c.rng_state = rng_;
  for (const auto& f : demos_->files()) c.demos.push_back(file_name(f));
  c.task = demos_->episode(0).task;
  c.weights = policy_.save_state();
  save_checkpoint(checkpoint_file(out_dir_), c);
  write_file_atomic(out_dir_ + "/loss.csv", loss_csv(losses_));
}

TrainStatus Trainer::run(const ProgressFn& progress, const CancelToken* cancel, int stop_at) {
  const auto t0 = std::chrono::steady_clock::now();
  const int start = iteration_;
  const int end = stop_at > 0 ? std::min(stop_at, config_.iterations) : config_.iterations;
  const int k = config_.policy.rotations;
  while (iteration_ < end) {
    if (cancel && cancel->cancelled()) {
      write_checkpoint();
      return TrainStatus::Cancelled;
    }
    const int e = static_cast<int>(splitmix64(&rng_) % demos_->size());
    const DemoEpisode& ep = demos_->episode(e);
    const DemoStep& st = ep.steps[splitmix64(&rng_) % ep.steps.size()];
    LearnImage im = make_learn_image(st.observation, config_.policy.downsample);
    PlaceLabel label = demo_label(st, im, k, config_.canonical_bins);
    augment(&im, &label, &rng_, config_.augmentation);
    if (!im.contains(label.pick) || !im.contains(label.place)) continue;  // label off the image
    const StepLosses l = policy_.train_step(im, label);
    ++iteration_;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    losses_.push_back({iteration_, l.attention, l.transport, seconds_before_ + secs});
    TrainIteration it;
    it.losses = losses_.back();
    it.iterations = config_.iterations;
    it.rate = (iteration_ - start) / std::max(secs, 1e-9);
    it.eta = (config_.iterations - iteration_) / std::max(it.rate, 1e-9);
    if (on_iteration_) on_iteration_(it);
    if (progress) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "iteration %d/%d: attention %.4f, transport %.4f, %.2f it/s, ETA %.0f s",
                    iteration_, config_.iterations, l.attention, l.transport, it.rate, it.eta);
      progress(static_cast<double>(iteration_) / config_.iterations, buf);
    }
    const bool snapshot = std::find(config_.snapshots.begin(), config_.snapshots.end(),
                                    iteration_) != config_.snapshots.end();
    if ((config_.checkpoint_every > 0 && iteration_ % config_.checkpoint_every == 0 &&
         iteration_ < end) ||
        snapshot)
      write_checkpoint();
    if (snapshot)
      write_file_atomic(snapshot_file(out_dir_, iteration_),
                        read_file(checkpoint_file(out_dir_), std::size_t(1) << 31));
  }
  write_checkpoint();
  return iteration_ >= config_.iterations ? TrainStatus::Finished : TrainStatus::Stopped;
}

}  // namespace ink
