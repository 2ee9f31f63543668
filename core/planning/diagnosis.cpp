#include "core/planning/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/planning/cost_map.h"
#include "core/scene/geometry2d.h"

namespace ink {
namespace {

const char* circuit_name(CircuitId c) {
  return c == CircuitId::A ? "A" : "B";
}

CircuitId other_circuit(CircuitId c) {
  return c == CircuitId::A ? CircuitId::B : CircuitId::A;
}

/// The scene circuit `c` is planned on: for B, A's planned ink painted first (plan_scene's
/// order).
/// A scene's items and the pixels of the cost map of one circuit that each one blocks itself.
struct ItemPixels {
  BlockingItem item;
  std::vector<int> px;
};

std::vector<ItemPixels> blocking_items(const Scene& s, const Terrain& t, CircuitId c) {
  std::vector<ItemPixels> items;
  const int n = t.cols() * t.rows();
  const double insul = s.planner.insulation_height;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    ItemPixels ip{{BlockingItem::Kind::Object, s.objects[k].id}, {}};
    for (int i = 0; i < n; ++i)
      if (t.object[i] == static_cast<int>(k)) ip.px.push_back(i);
    if (!ip.px.empty()) items.push_back(std::move(ip));
  }
  for (const ForbiddenZone& z : s.zones) {
    ItemPixels ip{{BlockingItem::Kind::Zone, z.id}, {}};
    const std::vector<Vec2> poly = z.polygon();
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Vec2& p : poly)
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    const int c0 = std::max(0, static_cast<int>(x0 / t.resolution())),
              c1 = std::min(t.cols() - 1, static_cast<int>(x1 / t.resolution()));
    const int r0 = std::max(0, static_cast<int>(y0 / t.resolution())),
              r1 = std::min(t.rows() - 1, static_cast<int>(y1 / t.resolution()));
    for (int r = r0; r <= r1; ++r)
      for (int col = c0; col <= c1; ++col) {
        const int i = r * t.cols() + col;
        const Vec2 p{(col + 0.5) * t.resolution(), (r + 0.5) * t.resolution()};
        const bool covered = t.object[i] >= 0 && t.height[i] >= insul;
        if (!covered && point_in_polygon(poly, p)) ip.px.push_back(i);
      }
    if (!ip.px.empty()) items.push_back(std::move(ip));
  }
  const CircuitId o = other_circuit(c);
  {
    ItemPixels ip{{BlockingItem::Kind::Ink, circuit_name(o)}, {}};
    const std::vector<float>& iz = t.ink_z[static_cast<int>(o)];
    for (int i = 0; i < n; ++i)
      if (!std::isnan(iz[i]) && t.height[i] - iz[i] < insul) ip.px.push_back(i);
    if (!ip.px.empty()) items.push_back(std::move(ip));
  }
  const Polarity own = circuit_polarity(c);
  for (std::size_t e = 0; e < s.electrodes.bars.size(); ++e) {
    const Electrode& bar = s.electrodes.bars[e];
    if (bar.polarity == own) continue;
    ItemPixels ip{{BlockingItem::Kind::Electrode,
                   std::string(circuit_name(o)) + (bar.side == Side::Robot ? ":robot" : ":power")},
                  {}};
    for (int i = 0; i < n; ++i)
      if (t.electrode[i] == static_cast<int>(e)) ip.px.push_back(i);
    if (!ip.px.empty()) items.push_back(std::move(ip));
  }
  return items;
}

/// 4-connected regions of free pixels: label per pixel (-1 blocked), sizes per label.
std::vector<int> label_regions(const CostMap& m, std::vector<int>* sizes) {
  const int cols = m.cols(), rows = m.rows(), n = cols * rows;
  std::vector<int> label(n, -1);
  std::vector<int> stack;
  sizes->clear();
  for (int s = 0; s < n; ++s) {
    if (!m.free(s) || label[s] >= 0) continue;
    const int l = static_cast<int>(sizes->size());
    sizes->push_back(0);
    stack.assign(1, s);
    label[s] = l;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++(*sizes)[l];
      const int c = i % cols, r = i / cols;
      const int nb[4] = {c > 0 ? i - 1 : -1, c + 1 < cols ? i + 1 : -1, r > 0 ? i - cols : -1,
                         r + 1 < rows ? i + cols : -1};
      for (int j : nb)
        if (j >= 0 && m.free(j) && label[j] < 0) label[j] = l, stack.push_back(j);
    }
  }
  return label;
}

/// Labels of the free regions within `radius` pixels of any of `px` (only their pixels on
/// the item's own boundary are scanned).
std::set<int> regions_near(const std::vector<int>& px, const std::vector<int>& label, int cols,
                           int rows, double radius) {
  std::vector<std::uint8_t> mine(label.size(), 0);
  for (int i : px) mine[i] = 1;
  const int R = static_cast<int>(std::ceil(radius));
  std::set<int> out;
  for (int i : px) {
    const int c = i % cols, r = i / cols;
    const bool inner = c > 0 && r > 0 && c + 1 < cols && r + 1 < rows && mine[i - 1] &&
                       mine[i + 1] && mine[i - cols] && mine[i + cols];
    if (inner) continue;
    for (int dr = -R; dr <= R; ++dr)
      for (int dc = -R; dc <= R; ++dc) {
        if (dr * dr + dc * dc > radius * radius) continue;
        const int cc = c + dc, rr = r + dr;
        if (cc < 0 || rr < 0 || cc >= cols || rr >= rows) continue;
        const int l = label[rr * cols + cc];
        if (l >= 0) out.insert(l);
      }
  }
  return out;
}

Vec2 pixel_xy(int i, int cols, double res) {
  return {(i % cols + 0.5) * res, (i / cols + 0.5) * res};
}

/// Where the cut between regions a and b is narrowest: the midpoint of their closest pair of
/// boundary pixels (of the pairs within 2 pixels of the closest, the one nearest the direct line
/// p0-p1 between the contacts: where the circuit would want to cross).
bool narrowest_place(const std::vector<int>& label, const CostMap& m, int a, int b, Vec2 p0,
                     Vec2 p1, Vec2* out) {
  const int cols = m.cols(), rows = m.rows();
  std::vector<int> ba, bb;
  for (int i = 0; i < cols * rows; ++i) {
    const int l = label[i];
    if (l != a && l != b) continue;
    const int c = i % cols, r = i / cols;
    const bool edge = c == 0 || r == 0 || c + 1 == cols || r + 1 == rows || !m.free(i - 1) ||
                      !m.free(i + 1) || !m.free(i - cols) || !m.free(i + cols);
    if (edge) (l == a ? ba : bb).push_back(i);
  }
  if (ba.empty() || bb.empty()) return false;
  const std::size_t step_a = 1 + ba.size() / 3000, step_b = 1 + bb.size() / 3000;
  auto d2 = [&](int i, int j) {
    const long dc = i % cols - j % cols, dr = i / cols - j / cols;
    return dc * dc + dr * dr;
  };
  long best = -1;
  for (std::size_t x = 0; x < ba.size(); x += step_a)
    for (std::size_t y = 0; y < bb.size(); y += step_b)
      if (const long d = d2(ba[x], bb[y]); best < 0 || d < best) best = d;
  const double within = std::pow(std::sqrt(static_cast<double>(best)) + 2, 2);
  double nearest = 1e18;
  for (std::size_t x = 0; x < ba.size(); x += step_a)
    for (std::size_t y = 0; y < bb.size(); y += step_b) {
      if (d2(ba[x], bb[y]) > within) continue;
      const Vec2 p = pixel_xy(ba[x], cols, m.resolution()), q = pixel_xy(bb[y], cols, m.resolution());
      const Vec2 mid{(p.x + q.x) / 2, (p.y + q.y) / 2};
      if (const double e = distance_to_segment(mid, p0, p1); e < nearest) nearest = e, *out = mid;
    }
  return true;
}

std::string mm(Vec2 p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.0f, %.0f) mm", p.x * 1e3, p.y * 1e3);
  return b;
}

/// The ramp a suggestion moves: the scene's first ramp, or a new one of the tasks' size.
Object ramp_of(const Scene& s) {
  for (const Object& o : s.objects)
    if (o.kind == ObjectKind::Ramp) return o;
  std::string id = "ramp";
  for (int k = 1; s.find_object(id) >= 0; ++k) id = "ramp" + std::to_string(k);
  return make_ramp(id, {}, 0.06, 0.012, 0.05, 0.045);
}

/// True when the object at its pose lies on the table, clear of the other objects and bars.
bool placeable(const Scene& s, const Object& o) {
  const auto corners = object_corners(o);
  for (const Vec2& c : corners)
    if (c.x < 0 || c.y < 0 || c.x > s.workspace.size_x || c.y > s.workspace.size_y) return false;
  for (const Object& other : s.objects)
    if (other.id != o.id && convex_overlap(corners, object_corners(other))) return false;
  for (const Electrode& e : s.electrodes.bars)
    if (convex_overlap(corners, electrode_corners(e))) return false;
  return true;
}

/// Points along a polyline at fractions of its length, with the local direction.
std::vector<std::pair<Vec2, double>> along(const std::vector<Vec3>& path,
                                           std::initializer_list<double> fractions) {
  std::vector<std::pair<Vec2, double>> out;
  if (path.size() < 2) return out;
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    total += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  for (double f : fractions) {
    double want = f * total, run = 0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double l = std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
      if (run + l >= want && l > 0) {
        const double u = (want - run) / l;
        out.push_back({{path[i - 1].x + u * (path[i].x - path[i - 1].x),
                        path[i - 1].y + u * (path[i].y - path[i - 1].y)},
                       std::atan2(path[i].y - path[i - 1].y, path[i].x - path[i - 1].x)});
        break;
      }
      run += l;
    }
  }
  return out;
}

/// The other circuit's ink as a polyline (its strokes in the scene, else its plan).
std::vector<Vec3> ink_line(const Scene& s, const ScenePlan& plan, CircuitId of) {
  for (const InkStroke& st : s.strokes)
    if (st.circuit == of && st.points.size() >= 2) return st.points;
  const CircuitPlan& p = plan.circuits[static_cast<int>(of)];
  return p.feasible ? p.path : std::vector<Vec3>{};
}

}  // namespace

std::string BlockingItem::text() const {
  switch (kind) {
    case Kind::Object: return id;
    case Kind::Zone: return "forbidden zone " + id;
    case Kind::Ink: return "circuit " + id + "'s ink";
    case Kind::Electrode: {
      const std::size_t colon = id.find(':');
      return "circuit " + id.substr(0, colon) + "'s " +
             (colon == std::string::npos ? std::string() : id.substr(colon + 1) + " ") +
             "electrode";
    }
    case Kind::TableEdge: return "the table edge";
  }
  return id;
}

std::string Suggestion::text() const {
  char b[200];
  const double deg = pose.yaw * 180 / M_PI;
  if (kind == Kind::RemoveObject) {
    if (taken_away) return "remove " + object + " (off the table: the scene has no waste zone)";
    return "remove " + object + " (to the waste zone at " + mm({pose.x, pose.y}) + ")";
  }
  const std::string what =
      kind == Kind::RampOverZone ? "forbidden zone " + target : "circuit " + target + "'s ink";
  std::snprintf(b, sizeof b, "a ramp (%s) across %s at %s, yaw %.0f deg",
                object.empty() ? "new" : object.c_str(), what.c_str(),
                mm({pose.x, pose.y}).c_str(), deg);
  return b;
}

Scene apply_suggestion(const Scene& scene, const ScenePlan& plan, CircuitId circuit,
                       const Suggestion& s) {
  // The move is the episode's last action: with inverted electrodes circuit A is already ink by
  // then (drawn one step before the last action), otherwise both are planned after it.
  Scene out = scene.electrodes.inverted ? circuit_scene(scene, plan, circuit) : scene;
  if (s.kind == Suggestion::Kind::RemoveObject) {
    const int i = out.find_object(s.object);
    if (i < 0) return out;
    if (s.taken_away)
      out.objects.erase(out.objects.begin() + i);
    else
      out.objects[i].pose = s.pose, out.objects[i].z = 0;
    return out;
  }
  const int i = s.object.empty() ? -1 : out.find_object(s.object);
  Object ramp = i >= 0 ? out.objects[i] : ramp_of(out);
  ramp.pose = s.pose;
  ramp.z = 0;
  if (i >= 0)
    out.objects[i] = ramp;
  else
    out.objects.push_back(ramp);
  return out;
}

std::array<CircuitDiagnosis, 2> diagnose_scene(const Scene& scene, const ScenePlan& plan,
                                                PlannerKind planner,
                                                const DiagnosisOptions& options,
                                                const CancelToken* cancel) {
  std::array<CircuitDiagnosis, 2> out;
  for (int ci = 0; ci < 2; ++ci) {
    const CircuitId c = ci == 0 ? CircuitId::A : CircuitId::B;
    CircuitDiagnosis& d = out[ci];
    d.circuit = c;
    const CircuitPlan& cp = plan.circuits[ci];
    d.feasible = cp.feasible;
    const bool detour = cp.feasible && !cp.drawn && cp.reward < options.detour_below;
    if (cp.feasible && !detour) continue;
    if (cancel && cancel->cancelled()) break;

    const Scene planned = circuit_scene(scene, plan, c);
    const Terrain t = build_terrain(planned);
    const CostMap m(planned, t, c);
    const int cols = m.cols(), rows = m.rows();
    const double radius = m.clearance() / m.resolution() + std::sqrt(0.5) + 1.5;
    std::vector<ItemPixels> items = blocking_items(planned, t, c);
    std::vector<BlockingItem> candidates;  // items a move could change

    if (!cp.feasible) {
      std::vector<int> sizes;
      const std::vector<int> label = label_regions(m, &sizes);
      const int ls = m.start() >= 0 ? label[m.start()] : -1;
      const int lg = m.goal() >= 0 ? label[m.goal()] : -1;
      auto near_pixel = [&](int p, const ItemPixels& ip) {
        for (int i : ip.px) {
          const double dc = i % cols - p % cols, dr = i / cols - p / cols;
          if (dc * dc + dr * dr <= radius * radius) return true;
        }
        return false;
      };
      const bool blocked_contact = ls < 0 || lg < 0;
      std::vector<std::set<int>> near(items.size());
      for (std::size_t k = 0; k < items.size(); ++k) {
        if (blocked_contact) {
          // An electrode covered or hemmed in: what lies on or beside its contact.
          for (int contact : {m.start(), m.goal()})
            if (contact >= 0 && label[contact] < 0 && near_pixel(contact, items[k]))
              d.blocked_by.push_back(items[k].item);
          continue;
        }
        near[k] = regions_near(items[k].px, label, cols, rows, radius);
        if (near[k].count(ls) && near[k].count(lg)) d.blocked_by.push_back(items[k].item);
      }
      if (!blocked_contact && d.blocked_by.empty()) {
        // No item borders both regions: the shortest chain of items from the robot
        // electrode's region to the power electrode's (regions joined by items they border).
        std::vector<int> via(sizes.size(), -2), prev(sizes.size(), -1);
        std::vector<int> queue{ls};
        via[ls] = -1;
        for (std::size_t q = 0; q < queue.size() && via[lg] == -2; ++q)
          for (std::size_t k = 0; k < items.size(); ++k)
            if (near[k].count(queue[q]))
              for (int l : near[k])
                if (via[l] == -2) via[l] = static_cast<int>(k), prev[l] = queue[q], queue.push_back(l);
        for (int l = lg; via[l] >= 0; l = prev[l]) d.blocked_by.push_back(items[via[l]].item);
      }
      // Electrodes are the rig's own: named only when nothing movable is in the cut.
      const bool movable = std::any_of(d.blocked_by.begin(), d.blocked_by.end(), [](const auto& b) {
        return b.kind != BlockingItem::Kind::Electrode && b.kind != BlockingItem::Kind::TableEdge;
      });
      if (movable)
        d.blocked_by.erase(std::remove_if(d.blocked_by.begin(), d.blocked_by.end(),
                                          [](const BlockingItem& b) {
                                            return b.kind == BlockingItem::Kind::Electrode;
                                          }),
                           d.blocked_by.end());
      if (d.blocked_by.empty()) d.blocked_by.push_back({BlockingItem::Kind::TableEdge, ""});
      // The object covering an electrode first.
      std::stable_sort(d.blocked_by.begin(), d.blocked_by.end(),
                       [](const BlockingItem& a, const BlockingItem& b) {
                         return static_cast<int>(a.kind) < static_cast<int>(b.kind);
                       });
      if (ls >= 0 && lg >= 0) {
        d.has_cut = narrowest_place(label, m, ls, lg, {m.start_point().x, m.start_point().y},
                                    {m.goal_point().x, m.goal_point().y}, &d.cut);
      } else {
        const int p = ls < 0 ? m.start() : m.goal();
        if (p >= 0) d.has_cut = true, d.cut = pixel_xy(p, cols, m.resolution());
      }
      candidates = d.blocked_by;
    } else {
      // A detour: the items near the path or near the direct line between the contacts.
      const Vec2 a{m.start_point().x, m.start_point().y}, b{m.goal_point().x, m.goal_point().y};
      const double reach = m.clearance() + 0.01;
      for (const ItemPixels& ip : items) {
        bool near = false;
        for (std::size_t k = 0; k < ip.px.size() && !near; k += 3) {
          const Vec2 p = pixel_xy(ip.px[k], cols, m.resolution());
          if (distance_to_segment(p, a, b) < reach) near = true;
          for (std::size_t j = 1; j < cp.path.size() && !near; ++j)
            near = distance_to_segment(p, {cp.path[j - 1].x, cp.path[j - 1].y},
                                       {cp.path[j].x, cp.path[j].y}) < reach;
        }
        if (near) candidates.push_back(ip.item);
      }
    }

    // One move per candidate, each checked by re-planning; the best pose per item kept.
    const Vec2 a{m.start_point().x, m.start_point().y}, b{m.goal_point().x, m.goal_point().y};
    const double line_yaw = std::atan2(b.y - a.y, b.x - a.x);
    std::vector<Suggestion> found;
    for (const BlockingItem& it : candidates) {
      if (cancel && cancel->cancelled()) break;
      std::vector<Suggestion> tries;
      if (it.kind == BlockingItem::Kind::Object) {
        const int oi = scene.find_object(it.id);
        if (oi < 0) continue;
        Suggestion s;
        s.kind = Suggestion::Kind::RemoveObject;
        s.target = s.object = it.id;
        if (scene.waste) {
          s.pose = {(scene.waste->min.x + scene.waste->max.x) / 2,
                    (scene.waste->min.y + scene.waste->max.y) / 2, 0};
        } else {
          s.taken_away = true;
        }
        tries.push_back(s);
      } else if (it.kind == BlockingItem::Kind::Zone || it.kind == BlockingItem::Kind::Ink) {
        const Object ramp = ramp_of(scene);
        const bool existing = scene.find_object(ramp.id) >= 0;
        std::vector<Pose2> poses;
        if (it.kind == BlockingItem::Kind::Zone) {
          const ForbiddenZone* z = nullptr;
          for (const ForbiddenZone& zz : scene.zones)
            if (zz.id == it.id) z = &zz;
          if (!z) continue;
          const std::vector<Vec2> poly = z->polygon();
          // Where the direct line crosses the zone, and the zone centre's foot on the line.
          double t0 = -1, t1 = -1;
          for (int k = 0; k <= 400; ++k) {
            const double u = k / 400.0;
            if (point_in_polygon(poly, {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)})) {
              if (t0 < 0) t0 = u;
              t1 = u;
            }
          }
          Vec2 cz{0, 0};
          for (const Vec2& p : poly) cz.x += p.x / poly.size(), cz.y += p.y / poly.size();
          const double L2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
          const double uf =
              L2 > 0 ? std::clamp(((cz.x - a.x) * (b.x - a.x) + (cz.y - a.y) * (b.y - a.y)) / L2,
                                  0.0, 1.0)
                     : 0;
          std::vector<Vec2> centres{{a.x + uf * (b.x - a.x), a.y + uf * (b.y - a.y)}, cz};
          if (t0 >= 0) {
            const double um = (t0 + t1) / 2;
            centres.insert(centres.begin(), {a.x + um * (b.x - a.x), a.y + um * (b.y - a.y)});
          }
          for (const Vec2& p : centres)
            for (double yaw : {line_yaw, z->center.yaw, z->center.yaw + M_PI / 2})
              poses.push_back({p.x, p.y, yaw});
        } else {
          // Where the direct line crosses the ink first, then along the ink; the ramp's travel
          // axis across the ink, then along the circuit's direct line.
          const std::vector<Vec3> ink = ink_line(scene, plan, other_circuit(c));
          std::vector<std::pair<Vec2, double>> spots;
          for (std::size_t k = 1; k < ink.size(); ++k) {
            const Vec2 p{ink[k - 1].x, ink[k - 1].y}, q{ink[k].x, ink[k].y};
            if (!segments_intersect(a, b, p, q)) continue;
            const double den = (b.x - a.x) * (q.y - p.y) - (b.y - a.y) * (q.x - p.x);
            if (std::fabs(den) < 1e-12) continue;
            const double u = ((p.x - a.x) * (q.y - p.y) - (p.y - a.y) * (q.x - p.x)) / den;
            spots.push_back({{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)},
                             std::atan2(q.y - p.y, q.x - p.x)});
          }
          for (const auto& sp : along(ink, {0.5, 0.35, 0.65})) spots.push_back(sp);
          for (const auto& [p, tangent] : spots)
            for (double yaw : {tangent + M_PI / 2, line_yaw}) poses.push_back({p.x, p.y, yaw});
        }
        // The spots can coincide (a zone centred on the line): each pose is tried once.
        std::vector<Pose2> distinct;
        for (const Pose2& p : poses)
          if (std::none_of(distinct.begin(), distinct.end(), [&](const Pose2& q) {
                return std::hypot(p.x - q.x, p.y - q.y) < 1e-3 &&
                       std::fabs(std::remainder(p.yaw - q.yaw, M_PI)) < 1e-3;
              }))
            distinct.push_back(p);
        for (const Pose2& p : distinct) {
          Suggestion s;
          s.kind = it.kind == BlockingItem::Kind::Zone ? Suggestion::Kind::RampOverZone
                                                       : Suggestion::Kind::RampOverInk;
          s.target = it.id;
          s.object = existing ? ramp.id : "";
          s.pose = {p.x, p.y, std::remainder(p.yaw, 2 * M_PI)};
          tries.push_back(s);
        }
      }
      Suggestion best;
      bool have = false;
      int since_feasible = 0;
      for (Suggestion& s : tries) {
        if (have && best.feasible_after && ++since_feasible > 4) break;  // four more at most
        if (cancel && cancel->cancelled()) break;
        const Scene mod = apply_suggestion(scene, plan, c, s);
        if (s.kind != Suggestion::Kind::RemoveObject) {
          const int ri = mod.find_object(s.object.empty() ? ramp_of(scene).id : s.object);
          if (ri < 0 || !placeable(mod, mod.objects[ri])) continue;
        }
        const ScenePlan after = plan_scene(mod, planner, cancel);
        s.reward_before = plan.total_reward;
        s.reward_after = after.total_reward;
        s.feasible_after = after.circuits[ci].feasible;
        if (!have || s.feasible_after > best.feasible_after ||
            (s.feasible_after == best.feasible_after && s.reward_after > best.reward_after))
          best = s, have = true;
        // The poses come most likely first: stop once the circuit is as short as it gets, or
        // four poses after the first that made it feasible.
        if (s.feasible_after && after.circuits[ci].reward >= 0.99) break;
      }
      if (!have) continue;
      const bool useful = cp.feasible ? best.reward_after >= plan.total_reward + options.min_gain
                                      : best.feasible_after;
      if (useful) found.push_back(best);
    }
    std::sort(found.begin(), found.end(), [](const Suggestion& x, const Suggestion& y) {
      return x.feasible_after != y.feasible_after ? x.feasible_after : x.reward_after > y.reward_after;
    });
    if (static_cast<int>(found.size()) > options.max_suggestions)
      found.resize(options.max_suggestions);
    d.suggestions = std::move(found);
    d.no_single_move = !cp.feasible && d.suggestions.empty();
  }
  return out;
}

}  // namespace ink
