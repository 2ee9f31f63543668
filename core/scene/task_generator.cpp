#include "core/scene/task_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scene/geometry2d.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

namespace ink {

std::uint64_t SeededRng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SeededRng::uniform(double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0));
}

int SeededRng::index(int n) {
  return static_cast<int>(next() % static_cast<std::uint64_t>(n));
}

namespace {

constexpr double kPi = 3.14159265358979323846;

struct TaskCounts {
  int obstacles, ramps, zones;
  bool inverted;
};

TaskCounts counts_of(const std::string& task) {
  if (task == "remove-obstacle") return {1, 0, 0, false};
  if (task == "remove-obstacles") return {3, 0, 0, false};
  if (task == "bridge-forbidden-zone") return {0, 1, 1, false};
  if (task == "bridge-forbidden-zones") return {0, 2, 2, false};
  if (task == "draw-above-circuit") return {0, 1, 0, true};
  if (task == "remove-obstacle+bridge-forbidden-zone") return {1, 1, 1, false};
  if (task == "all-in-one") return {2, 1, 1, true};
  throw std::invalid_argument("unknown task \"" + task + "\"");
}

struct Line {
  Vec2 a, b;
  double angle() const { return std::atan2(b.y - a.y, b.x - a.x); }
  Vec2 at(double t) const { return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; }
};

Line circuit_line(const Scene& s, CircuitId c) {
  const Polarity p = circuit_polarity(c);
  return {electrode_tip(s.electrode(Side::Robot, p), s.workspace),
          electrode_tip(s.electrode(Side::Power, p), s.workspace)};
}

/// Ramp dimensions shared by all tasks: 12 mm deck (>= 8 mm insulation), slope 0.27 (< 0.5).
Object task_ramp(const std::string& id) {
  return make_ramp(id, {}, 0.06, 0.012, 0.05, 0.045);
}

const Color kObstacleColors[] = {
    {200, 60, 60}, {60, 150, 70}, {150, 70, 170}, {230, 130, 40}, {70, 160, 190}};

/// An obstacle across a circuit line near one of its ends (often covering the electrode tip).
Object make_obstacle(SeededRng& rng, const std::string& id, ObjectKind kind, const Line& line) {
  Object o;
  o.id = id;
  o.kind = kind;
  const double along = rng.uniform(0.04, 0.06), across = rng.uniform(0.08, 0.14);
  double t = rng.uniform(0.0, 0.2);
  if (rng.index(2)) t = 1 - t;
  const Vec2 c = line.at(t);
  const double lateral = rng.uniform(-0.01, 0.01), ang = line.angle();
  o.pose.x = c.x - std::sin(ang) * lateral;
  o.pose.y = c.y + std::cos(ang) * lateral;
  if (kind == ObjectKind::Cuboid) {
    o.size = {along, across, rng.uniform(0.03, 0.05)};
    o.pose.yaw = ang + rng.uniform(-0.25, 0.25);
  } else {  // prism ridge (local x) across the line
    o.size = {across, along, rng.uniform(0.03, 0.04)};
    o.pose.yaw = ang + kPi / 2 + rng.uniform(-0.25, 0.25);
  }
  o.color = kObstacleColors[rng.index(5)];
  return o;
}

/// Waste slot k: long side along world x.
Pose2 waste_slot(const Object& o, int k) {
  const double xs[3] = {0.16, 0.32, 0.48};
  const bool long_is_local_y = o.size.y > o.size.x;
  return {xs[k % 3], 0.535, long_is_local_y ? kPi / 2 : 0.0};
}

/// Where the oracle may pick `o` (the pick is at its pose) and place it: within the arm's
/// straight-down grasp reach, on the table clear of other objects, the waste zone and zones.
bool footprint_ok(const Scene& s, const Object& o, double margin) {
  if (!within_grasp_reach(s.robot, {o.pose.x, o.pose.y})) return false;
  for (Vec2 p : object_corners(o))
    if (p.x < margin || p.y < margin || p.x > s.workspace.size_x - margin ||
        p.y > s.workspace.size_y - margin)
      return false;
  auto grown = [&](const Object& x) {
    Object g = x;
    g.size.x += 2 * margin;
    g.size.y += 2 * margin;
    if (g.kind == ObjectKind::Ramp) g.deck_length += 2 * margin;
    return object_corners(g);
  };
  for (const Object& other : s.objects)
    if (convex_overlap(grown(o), object_corners(other))) return false;
  if (s.waste) {
    const std::array<Vec2, 4> w{{{s.waste->min.x, s.waste->min.y},
                                 {s.waste->max.x, s.waste->min.y},
                                 {s.waste->max.x, s.waste->max.y},
                                 {s.waste->min.x, s.waste->max.y}}};
    if (convex_overlap(object_corners(o), w)) return false;
  }
  for (const ForbiddenZone& z : s.zones) {
    const auto poly = z.polygon();
    if (poly.size() == 4 && convex_overlap(object_corners(o), {poly[0], poly[1], poly[2], poly[3]}))
      return false;
  }
  return true;
}

/// A forbidden band across horizontal circuit `c`, from the workspace edge to just short of
/// the other circuit, so that `c` cannot go around it.
ForbiddenZone blocking_band(SeededRng& rng, const Scene& s, CircuitId c, double x_lo, double x_hi) {
  const Line mine = circuit_line(s, c),
             other = circuit_line(s, c == CircuitId::A ? CircuitId::B : CircuitId::A);
  // Too narrow for a circuit to pass between the band and the other circuit (it needs its
  // clearance on both sides), wide enough that the other circuit keeps its own clearance.
  const double gap = rng.uniform(0.005, 0.007);
  double y0, y1;
  if (other.a.y > mine.a.y) {
    y0 = 0;
    y1 = other.a.y - gap;
  } else {
    y0 = other.a.y + gap;
    y1 = s.workspace.size_y;
  }
  ForbiddenZone z;
  z.shape = ZoneShape::Rect;
  z.center = {rng.uniform(x_lo, x_hi), (y0 + y1) / 2, 0};
  z.size = {rng.uniform(0.02, 0.03), y1 - y0};
  return z;
}

/// A ramp parked off the circuit lines (bottom strip or top-right corner).
bool park_ramp(SeededRng& rng, Scene& s, Object ramp) {
  for (int k = 0; k < 50; ++k) {
    if (rng.index(2))
      ramp.pose = {rng.uniform(0.15, 0.65), rng.uniform(0.06, 0.10), 0};
    else
      ramp.pose = {rng.uniform(0.65, 0.72), rng.uniform(0.50, 0.54), 0};
    ramp.pose.yaw = (rng.index(2) ? kPi : 0.0) + rng.uniform(-0.2, 0.2);
    if (footprint_ok(s, ramp, 0.01)) {
      s.objects.push_back(ramp);
      return true;
    }
  }
  return false;
}

/// Whether the oracle's pick of a.object leaves room for the open fingers in `s`; if so, moves
/// the object to a's place (kinematically, as the scorer does).
bool pick_clear_then_place(Scene& s, const OracleAction& a) {
  const int i = s.find_object(a.object);
  if (i < 0) return false;
  Object& o = s.objects[static_cast<std::size_t>(i)];
  if (pick_finger_blocker(s, i, oracle_pick(o)) >= 0) return false;
  o.pose = a.place;
  return true;
}

/// Orders the obstacle removals so that each pick finds room for the open fingers: first the
/// earliest whose fingertips are clear of what still stands (an obstacle beside a taller one
/// goes after it). False when no order does (the layout is resampled).
bool order_removals(const Scene& s, std::vector<OracleAction>* fixed) {
  Scene now = s;
  std::vector<OracleAction> left = *fixed, done;
  while (!left.empty()) {
    auto it = std::find_if(left.begin(), left.end(),
                           [&](const OracleAction& a) { return pick_clear_then_place(now, a); });
    if (it == left.end()) return false;
    done.push_back(*it);
    left.erase(it);
  }
  *fixed = std::move(done);
  return true;
}

struct Layout {
  Scene scene;
  std::vector<OracleAction> fixed;                      ///< obstacle removals, in order
  std::vector<std::vector<OracleAction>> ramp_options;  ///< per ramp: candidate placements
};

bool sample_layout(const std::string& task, SeededRng& rng, Layout* out) {
  const TaskCounts n = counts_of(task);
  Scene s = make_empty_scene(n.inverted);
  s.waste = WasteZone{{0.08, 0.48}, {0.56, 0.59}, {70, 110, 220}, ""};
  const Line la = circuit_line(s, CircuitId::A), lb = circuit_line(s, CircuitId::B);
  Layout L;
  int zone_id = 0;

  // Zones, and the ramp each needs (normal layout: a blocking band per bridged circuit).
  std::vector<CircuitId> bridged;
  if (!n.inverted) {
    if (n.zones == 2)
      bridged = {CircuitId::A, CircuitId::B};
    else if (n.zones == 1)
      bridged = {rng.index(2) ? CircuitId::A : CircuitId::B};
    std::vector<std::pair<double, double>> ranges = {{0.22, 0.36}, {0.44, 0.58}};
    if (rng.index(2)) std::swap(ranges[0], ranges[1]);
    for (std::size_t k = 0; k < bridged.size(); ++k) {
      ForbiddenZone z = bridged.size() == 1
                            ? blocking_band(rng, s, bridged[k], 0.25, 0.55)
                            : blocking_band(rng, s, bridged[k], ranges[k].first, ranges[k].second);
      z.id = "zone" + std::to_string(++zone_id);
      s.zones.push_back(z);
    }
  } else if (n.zones > 0) {
    // All-in-one: a patch on or beside one of the crossing lines.
    const Line& l = rng.index(2) ? la : lb;
    const Vec2 c = l.at(rng.uniform(0.3, 0.7));
    ForbiddenZone z;
    z.id = "zone" + std::to_string(++zone_id);
    z.center = {c.x, c.y + rng.uniform(-0.02, 0.02), rng.uniform(0, kPi)};
    z.size = {rng.uniform(0.04, 0.07), rng.uniform(0.04, 0.07)};
    s.zones.push_back(z);
  }

  // Obstacles near electrode ends, across a circuit line.
  for (int k = 0; k < n.obstacles; ++k) {
    ObjectKind kind = rng.index(2) ? ObjectKind::Cuboid : ObjectKind::Prism;
    if (task == "all-in-one") kind = k == 0 ? ObjectKind::Prism : ObjectKind::Cuboid;
    bool placed = false;
    for (int tries = 0; tries < 50 && !placed; ++tries) {
      Object o =
          make_obstacle(rng, "obstacle" + std::to_string(k + 1), kind, rng.index(2) ? la : lb);
      const Pose2 slot = waste_slot(o, k);
      if (footprint_ok(s, o, 0.005) && within_grasp_reach(s.robot, {slot.x, slot.y})) {
        s.objects.push_back(o);
        L.fixed.push_back({o.id, slot});
        placed = true;
      }
    }
    if (!placed) return false;
  }

  // Ramps: parked, with the placements the oracle may choose from.
  for (int k = 0; k < n.ramps; ++k) {
    Object ramp = task_ramp("ramp" + std::to_string(k + 1));
    if (!park_ramp(rng, s, ramp)) return false;
    std::vector<OracleAction> options;
    auto add = [&](Pose2 place) {
      if (within_grasp_reach(s.robot, {place.x, place.y})) options.push_back({ramp.id, place});
    };
    if (!n.inverted) {
      const ForbiddenZone& z = s.zones[k];
      add({z.center.x, circuit_line(s, bridged[k]).a.y, 0});
    } else {
      for (double t : {0.3, 0.4, 0.5, 0.6, 0.7})
        for (double yaw : {kPi / 4, kPi / 2, 3 * kPi / 4}) add({la.at(t).x, la.at(t).y, yaw});
    }
    if (options.empty()) return false;
    L.ramp_options.push_back(options);
  }
  s.task.name = task;
  s.task.steps = n.obstacles + n.ramps;
  L.scene = std::move(s);
  *out = std::move(L);
  return true;
}

}  // namespace

GeneratedTask generate_task(const std::string& task, std::uint64_t seed,
                            const EpisodeScorer& scorer, const GeneratorOptions& opt,
                            const CancelToken* cancel) {
  counts_of(task);                           // throws for an unknown task
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the task name: portable
  for (char ch : task) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  SeededRng rng(seed * 0x2545F4914F6CDD1Dull ^ h);
  for (int attempt = 1; attempt <= opt.max_attempts; ++attempt) {
    if (cancel && cancel->cancelled()) throw Error("", "generate", "cancelled");
    Layout L;
    if (!sample_layout(task, rng, &L) || !order_removals(L.scene, &L.fixed)) continue;
    // Candidate oracles: obstacle removals first, then one placement per ramp. Ramps are
    // chosen greedily one after the other, keeping the best total so far.
    std::vector<OracleAction> best = L.fixed;
    double best_score = -1;
    for (const auto& options : L.ramp_options) {
      std::vector<OracleAction> best_here;
      double score_here = -1;
      for (const auto& o : options) {
        std::vector<OracleAction> cand = best;
        cand.push_back(o);
        const double sc = scorer(L.scene, cand);
        if (sc > score_here) {
          score_here = sc;
          best_here = cand;
        }
      }
      best = best_here;
      best_score = score_here;
    }
    if (L.ramp_options.empty()) best_score = scorer(L.scene, best);
    if (!blocked_oracle_picks(L.scene, best).empty()) continue;  // a ramp beside what stands
    const double before = scorer(L.scene, {});
    if (best_score >= opt.solved && before <= best_score - opt.min_gain) {
      GeneratedTask g;
      g.scene = std::move(L.scene);
      g.scene.task.seed = seed;
      g.scene.task.oracle = best;
      g.scene.name = task + "-" + std::to_string(seed);
      g.reward_before = before;
      g.reward_after = best_score;
      g.attempts = attempt;
      return g;
    }
  }
  throw Error("", "generate",
              "no solvable layout for task \"" + task + "\" and seed " + std::to_string(seed) +
                  " after " + std::to_string(opt.max_attempts) + " attempts");
}

}  // namespace ink
