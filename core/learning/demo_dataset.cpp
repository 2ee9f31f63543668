#include "core/learning/demo_dataset.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "core/learning/binary_file.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/version.h"

namespace ink {
namespace {

constexpr char kMagic[8] = {'I', 'N', 'K', 'D', 'E', 'M', 'O', '\n'};
constexpr std::size_t kMaxDemoBytes = std::size_t(1) << 30;

using binfile::get;
using binfile::put;

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

Pose2 pose_from(const nlohmann::json& j, const std::string& file, const std::string& field) {
  if (!j.is_object()) throw Error(file, field, "expected an object {x, y, yaw}");
  Pose2 p;
  for (auto [k, dst] : {std::pair<const char*, double*>{"x", &p.x}, {"y", &p.y}, {"yaw", &p.yaw}}) {
    if (!j.contains(k) || !j[k].is_number())
      throw Error(file, field + "." + k, "missing or not a number");
    *dst = j[k].get<double>();
  }
  return p;
}

const std::set<std::string> kKnown = {"format", "version",   "task", "seed",
                                      "reward", "threshold", "steps", "inkstudio"};

}  // namespace

std::uint64_t train_seed(std::uint64_t base, int i) {
  return 2 * (base + static_cast<std::uint64_t>(i));
}
std::uint64_t test_seed(std::uint64_t base, int i) {
  return train_seed(base, i) + 1;
}

std::string demo_file_name(std::uint64_t seed) {
  return "episode_" + std::to_string(seed) + ".inkdemo";
}

void save_demo(const std::string& path, const DemoEpisode& d) {
  nlohmann::json h = d.extra.is_object() ? d.extra : nlohmann::json::object();
  h["format"] = "inkstudio-demo";
  h["version"] = kDemoFormatVersion;
  h["task"] = d.task;
  h["seed"] = d.seed;
  h["reward"] = d.reward;
  h["threshold"] = d.threshold;
  h["inkstudio"] = version_json();  // the build that recorded it
  h["steps"] = nlohmann::json::array();
  std::string raw;
  for (const DemoStep& s : d.steps) {
    const FusedHeightmap& m = s.observation;
    h["steps"].push_back({{"pick", pose_json(s.action.pick)},
                          {"place", pose_json(s.action.place)},
                          {"symmetry", s.symmetry},
                          {"cols", m.cols},
                          {"rows", m.rows},
                          {"resolution", m.resolution}});
    raw.append(reinterpret_cast<const char*>(m.rgb.data()), m.rgb.size());
    raw.append(reinterpret_cast<const char*>(m.height.data()), m.height.size() * sizeof(float));
  }
  uLongf zlen = compressBound(raw.size());
  std::string z(zlen, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &zlen,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6) != Z_OK)
    throw Error(path, "", "compression failed");
  z.resize(zlen);
  std::string out = binfile::begin(kMagic, kDemoFormatVersion, h);
  put<std::uint64_t>(&out, z.size());
  put<std::uint64_t>(&out, raw.size());
  put<std::uint32_t>(&out, static_cast<std::uint32_t>(
                               crc32(0, reinterpret_cast<const Bytef*>(raw.data()), raw.size())));
  out += z;
  write_file_atomic(path, out);
}

DemoEpisode load_demo(const std::string& path) {
  const std::string s = read_file(path, kMaxDemoBytes);
  binfile::Header bh = binfile::read_header(s, path, kMagic, kDemoFormatVersion, "inkstudio-demo",
                                            "demonstration file");
  std::size_t pos = bh.payload;
  const nlohmann::json& h = bh.json;
  DemoEpisode d;
  d.version = static_cast<int>(bh.version);
  auto num = [&](const char* k) {
    if (!h.contains(k) || !h[k].is_number()) throw Error(path, k, "missing or not a number");
    return h[k];
  };
  if (!h.contains("task") || !h["task"].is_string())
    throw Error(path, "task", "missing or not a string");
  d.task = h["task"].get<std::string>();
  if (!num("seed").is_number_unsigned()) throw Error(path, "seed", "expected an unsigned integer");
  d.seed = h["seed"].get<std::uint64_t>();
  d.reward = num("reward").get<double>();
  d.threshold = num("threshold").get<double>();
  const std::string expect = demo_file_name(d.seed);
  const std::string name = std::filesystem::path(path).filename().string();
  if (name != expect)
    throw Error(
        path, "seed",
        "the file holds seed " + std::to_string(d.seed) + ", so it must be named " + expect);
  if (!h.contains("steps") || !h["steps"].is_array() || h["steps"].empty())
    throw Error(path, "steps", "expected a non-empty array");
  std::uint64_t zlen = 0, rawlen = 0;
  std::uint32_t crc = 0;
  if (!get(s, &pos, &zlen) || !get(s, &pos, &rawlen) || !get(s, &pos, &crc) ||
      pos + zlen != s.size())
    throw Error(path, "payload",
                "truncated or trailing bytes (file has " + std::to_string(s.size()) + " bytes)");
  std::size_t need = 0;
  for (std::size_t i = 0; i < h["steps"].size(); ++i) {
    const nlohmann::json& j = h["steps"][i];
    const std::string f = "steps[" + std::to_string(i) + "]";
    DemoStep st;
    st.action.pick = pose_from(j.value("pick", nlohmann::json()), path, f + ".pick");
    st.action.place = pose_from(j.value("place", nlohmann::json()), path, f + ".place");
    if (d.version >= 2) {
      const nlohmann::json sym = j.value("symmetry", nlohmann::json());
      if (!sym.is_number_integer() || sym.get<int>() < 1 || sym.get<int>() > 64)
        throw Error(path, f + ".symmetry", "expected an integer 1..64");
      st.symmetry = sym.get<int>();
    }
    if (!j.value("cols", nlohmann::json()).is_number_integer() ||
        !j.value("rows", nlohmann::json()).is_number_integer() ||
        !j.value("resolution", nlohmann::json()).is_number())
      throw Error(path, f, "cols, rows (integers) and resolution (number) required");
    st.observation.cols = j["cols"].get<int>();
    st.observation.rows = j["rows"].get<int>();
    st.observation.resolution = j["resolution"].get<double>();
    if (st.observation.cols <= 0 || st.observation.rows <= 0 || st.observation.cols > 4096 ||
        st.observation.rows > 4096 || st.observation.resolution <= 0)
      throw Error(path, f, "image size or resolution out of range");
    need += static_cast<std::size_t>(st.observation.cols) * st.observation.rows * 7;
    d.steps.push_back(std::move(st));
  }
  if (rawlen != need)
    throw Error(
        path, "payload",
        "holds " + std::to_string(rawlen) + " bytes, the steps need " + std::to_string(need));
  std::string raw(rawlen, '\0');
  uLongf out = rawlen;
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &out,
                 reinterpret_cast<const Bytef*>(s.data() + pos), zlen) != Z_OK ||
      out != rawlen || crc32(0, reinterpret_cast<const Bytef*>(raw.data()), raw.size()) != crc)
    throw Error(path, "payload", "corrupt (zlib or CRC-32 check failed)");
  std::size_t at = 0;
  for (DemoStep& st : d.steps) {
    FusedHeightmap& m = st.observation;
    const std::size_t n = static_cast<std::size_t>(m.cols) * m.rows;
    m.rgb.assign(raw.begin() + at, raw.begin() + at + 3 * n);
    at += 3 * n;
    m.height.resize(n);
    std::memcpy(m.height.data(), raw.data() + at, n * sizeof(float));
    at += n * sizeof(float);
    m.seen.assign(n, 1);
  }
  for (auto it = h.begin(); it != h.end(); ++it)
    if (!kKnown.count(it.key())) d.extra[it.key()] = it.value();
  return d;
}

void require_current_demo(const DemoEpisode& d, const std::string& path) {
  if (d.version < kDemoFormatVersion)
    throw Error(path, "version",
                "format " + std::to_string(d.version) +
                    " records the last step blind to circuit A's ink and without the objects' "
                    "symmetry: regenerate the demonstrations (inkctl demos into a new folder)");
}

std::string demo_task_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir, "", "not a folder");
  auto has_demos = [&](const fs::path& p) {
    for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".inkdemo") return true;
    return false;
  };
  if (has_demos(dir)) return dir;
  std::vector<std::string> tasks;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec) && has_demos(it->path())) tasks.push_back(it->path().string());
  std::sort(tasks.begin(), tasks.end());
  if (tasks.size() == 1) return tasks[0];
  if (tasks.empty()) throw Error(dir, "", "no demonstrations (no *.inkdemo files in it or in a task folder below it)");
  std::string names;
  for (const auto& t : tasks) names += (names.empty() ? "" : ", ") + fs::path(t).filename().string();
  throw Error(dir, "", "holds demonstrations of several tasks (" + names + "): name one folder");
}

DemoEpisode record_oracle_episode(Environment& env, const std::string& task, std::uint64_t seed) {
  DemoEpisode d;
  d.task = task;
  d.seed = seed;
  Observation obs = env.reset(task, seed);
  Action a;
  while (env.steps_taken() < env.episode_steps() && env.oracle_action(&a)) {
    int symmetry = 1;
    const Scene now = env.scene();
    const int o = now.find_object(env.initial_scene().task.oracle[env.steps_taken()].object);
    if (o >= 0) symmetry = rotational_symmetry(now.objects[o]);
    d.steps.push_back({obs.heightmap, a, symmetry});
    d.steps.back().observation.seen.clear();
    StepResult r = env.step(a);
    if (r.done) d.reward = r.reward;
    obs = std::move(r.observation);
  }
  return d;
}

namespace {

void write_report(const std::string& file, const DemoOptions& o, const DemoReport& r) {
  nlohmann::json j;
  j["format"] = "inkstudio-demo-run";
  j["version"] = 1;
  j["task"] = o.task;
  j["seed"] = o.seed;
  j["threshold"] = o.threshold;
  j["accepted"] = r.accepted;
  j["rejected"] = r.rejected;
  j["no_scene"] = r.no_scene;
  j["tries"] = r.tries;
  j["accepted_seeds"] = r.accepted_seeds;
  j["rejected_seeds"] = nlohmann::json::array();
  for (auto [s, rew] : r.rejected_seeds)
    j["rejected_seeds"].push_back({{"seed", s}, {"reward", rew}});
  write_file_atomic(file, j.dump(2) + "\n");
}

}  // namespace

DemoReport generate_demos(Environment& env, const DemoOptions& o, const std::string& out_dir,
                          const ProgressFn& progress, const CancelToken* cancel) {
  const std::string dir = out_dir + "/" + o.task;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec))
    throw Error(dir, "", "cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
  const std::string report_file = dir + "/demos.json";
  std::set<std::uint64_t> known_no_scene;
  std::map<std::uint64_t, double> known_rejected;  // seed -> its final reward
  if (std::filesystem::exists(report_file)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(read_file(report_file, 1 << 24));
      if (j.value("threshold", -1.0) == o.threshold) {
        for (const auto& e : j.value("rejected_seeds", nlohmann::json::array())) {
          if (e.value("reward", 0.0) < 0)
            known_no_scene.insert(e.value("seed", 0ull));
          else
            known_rejected[e.value("seed", 0ull)] = e.value("reward", 0.0);
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(report_file, "", std::string("not a demo run report: ") + e.what());
    }
  }
  DemoReport r;
  const int max_tries = o.max_tries > 0 ? o.max_tries : 3 * o.episodes + 20;
  for (int i = 0; r.accepted < o.episodes && i < max_tries; ++i) {
    if (cancel && cancel->cancelled()) {
      r.cancelled = true;
      break;
    }
    const std::uint64_t seed = train_seed(o.seed, i);
    ++r.tries;
    const std::string file = dir + "/" + demo_file_name(seed);
    if (std::filesystem::exists(file)) {
      const DemoEpisode have = load_demo(file);  // throws naming the file if it is damaged
      require_current_demo(have, file);
      if (have.task != o.task)
        throw Error(file, "task", "a demonstration of " + have.task + ", not of " + o.task);
      if (have.reward < o.threshold)
        throw Error(file, "reward",
                    "reward " + std::to_string(have.reward) + " is below this run's threshold " +
                        std::to_string(o.threshold) + " (use another --out)");
      ++r.accepted;
      r.accepted_seeds.push_back(seed);
      continue;
    }
    if (known_no_scene.count(seed)) {
      ++r.no_scene;
      r.rejected_seeds.push_back({seed, -1.0});
      continue;
    }
    if (const auto k = known_rejected.find(seed); k != known_rejected.end()) {
      ++r.rejected;
      r.rejected_seeds.push_back({seed, k->second});
      continue;
    }
    DemoEpisode d;
    try {
      d = record_oracle_episode(env, o.task, seed);
    } catch (const Error&) {
      ++r.no_scene;  // generator found no layout: recorded with reward -1
      r.rejected_seeds.push_back({seed, -1.0});
      write_report(report_file, o, r);
      continue;
    }
    d.threshold = o.threshold;
    if (d.reward >= o.threshold) {
      save_demo(file, d);
      ++r.accepted;
      r.accepted_seeds.push_back(seed);
    } else {
      ++r.rejected;
      r.rejected_seeds.push_back({seed, d.reward});
    }
    write_report(report_file, o, r);
    if (progress)
      progress(static_cast<double>(r.accepted) / o.episodes,
               "seed " + std::to_string(seed) + " reward " + std::to_string(d.reward));
  }
  write_report(report_file, o, r);
  return r;
}

DemoDataset DemoDataset::load(const std::string& task_dir, int limit) {
  std::vector<std::pair<std::uint64_t, std::string>> found;
  std::error_code ec;
  if (!std::filesystem::is_directory(task_dir, ec))
    throw Error(task_dir, "", "not a folder of demonstrations");
  for (const auto& e : std::filesystem::directory_iterator(task_dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".inkdemo") continue;
    if (name.rfind("episode_", 0) != 0)
      throw Error(e.path().string(), "", "demonstration files are named episode_<seed>.inkdemo");
    const std::string num = name.substr(8, name.size() - 8 - 8);
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos)
      throw Error(e.path().string(), "", "demonstration files are named episode_<seed>.inkdemo");
    found.push_back({std::stoull(num), e.path().string()});
  }
  std::sort(found.begin(), found.end());
  if (limit > 0 && static_cast<int>(found.size()) > limit) found.resize(limit);
  DemoDataset ds;
  std::filesystem::path tp = std::filesystem::path(task_dir).lexically_normal();
  if (tp.filename().empty()) tp = tp.parent_path();  // "DIR/task/"
  const std::string task = tp.filename().string();
  for (const auto& [seed, file] : found) {
    DemoEpisode d = load_demo(file);
    require_current_demo(d, file);
    if (d.task != task)
      throw Error(file, "task", "the file holds task " + d.task + " but lies in folder " + task);
    if (d.seed % 2 != 0)
      throw Error(file, "seed", "odd seeds are test seeds, never demonstrations");
    ds.episodes_.push_back(std::move(d));
    ds.files_.push_back(file);
  }
  return ds;
}

// Sums in the fields while accumulating: color_mean = sum c, color_std = sum c^2 (per colour
// sample), height likewise; pixels counts pixels.
void accumulate_statistics(const DemoDataset& ds, DemoStatistics* s) {
  for (int i = 0; i < ds.size(); ++i)
    for (const DemoStep& st : ds.episode(i).steps) {
      const FusedHeightmap& m = st.observation;
      for (std::size_t p = 0; p < m.height.size(); ++p) {
        for (int k = 0; k < 3; ++k) {
          const double c = m.rgb[3 * p + k] / 255.0;
          s->color_mean += c;
          s->color_std += c * c;
        }
        s->height_mean += m.height[p];
        s->height_std += double(m.height[p]) * m.height[p];
        ++s->pixels;
      }
    }
}

DemoStatistics finish_statistics(const DemoStatistics& s) {
  DemoStatistics r;
  r.pixels = s.pixels;
  if (s.pixels == 0) return r;
  const double nc = 3.0 * s.pixels, nh = static_cast<double>(s.pixels);
  r.color_mean = s.color_mean / nc;
  r.color_std = std::sqrt(std::max(0.0, s.color_std / nc - r.color_mean * r.color_mean));
  r.height_mean = s.height_mean / nh;
  r.height_std = std::sqrt(std::max(0.0, s.height_std / nh - r.height_mean * r.height_mean));
  return r;
}

}  // namespace ink
