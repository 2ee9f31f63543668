#include "core/planning/blocking_edges.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/scene/geometry2d.h"

namespace ink {

namespace {

using Poly = std::vector<Vec2>;
using Spans = std::vector<std::pair<double, double>>;

constexpr double kPi = 3.14159265358979323846;

Vec2 lerp(Vec2 a, Vec2 b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

/// Axis-aligned bounding box.
struct Box {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(Vec2 p) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  bool meets(const Box& b) const { return x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1; }
};
template <class Pts>
Box box_of(const Pts& pts) {
  Box b;
  for (Vec2 p : pts) b.add(p);
  return b;
}

/// The rectangle [u0, u1] x [v0, v1] of an object's frame, counter-clockwise, in the world.
Poly local_rect(const Pose2& pose, double u0, double u1, double v0, double v1) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  auto at = [&](double u, double v) {
    return Vec2{pose.x + c * u - s * v, pose.y + s * u + c * v};
  };
  return {at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)};
}

/// The part of an object's footprint whose top is at least `height` above the table (a
/// rectangle for every kind, since each top falls off along one axis), or empty.
Poly cover_rect(const Object& o, double height) {
  const double hl = object_length(o) / 2, hw = o.size.y / 2, rel = height - o.z;
  if (rel <= 0) return local_rect(o.pose, -hl, hl, -hw, hw);
  if (o.size.z < rel) return {};
  switch (o.kind) {
    case ObjectKind::Cuboid:
      return local_rect(o.pose, -hl, hl, -hw, hw);
    case ObjectKind::Prism: {
      const double v = hw * (1 - rel / o.size.z);
      return v > 0 ? local_rect(o.pose, -hl, hl, -v, v) : Poly{};
    }
    case ObjectKind::Ramp: {
      const double u = o.deck_length / 2 + o.slope_length * (1 - rel / o.size.z);
      return u > 0 ? local_rect(o.pose, -u, u, -hw, hw) : Poly{};
    }
  }
  return {};
}

/// The parts of an object's footprint whose top is below `height` above the table (rectangles:
/// the flanks of a prism, the lower slopes of a ramp, or all of it).
std::vector<Poly> below_rects(const Object& o, double height) {
  const double hl = object_length(o) / 2, hw = o.size.y / 2, rel = height - o.z;
  if (rel <= 0) return {};
  if (rel >= o.size.z) return {local_rect(o.pose, -hl, hl, -hw, hw)};
  switch (o.kind) {
    case ObjectKind::Cuboid:
      return {};
    case ObjectKind::Prism: {
      const double v = hw * (1 - rel / o.size.z);
      return {local_rect(o.pose, -hl, hl, v, hw), local_rect(o.pose, -hl, hl, -hw, -v)};
    }
    case ObjectKind::Ramp: {
      const double u = o.deck_length / 2 + o.slope_length * (1 - rel / o.size.z);
      return {local_rect(o.pose, u, hl, -hw, hw), local_rect(o.pose, -hl, -u, -hw, hw)};
    }
  }
  return {};
}

/// `subject` clipped to the convex counter-clockwise polygon `clip` (Sutherland-Hodgman).
Poly clip_convex(Poly subject, const Poly& clip) {
  for (std::size_t i = 0, j = clip.size() - 1; i < clip.size() && !subject.empty(); j = i++) {
    const Vec2 a = clip[j], b = clip[i];
    auto side = [&](Vec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
    Poly out;
    for (std::size_t k = 0, l = subject.size() - 1; k < subject.size(); l = k++) {
      const Vec2 p = subject[l], q = subject[k];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(lerp(p, q, sp / (sp - sq)));
    }
    subject.swap(out);
  }
  return subject;
}

/// Parameters t in (0, 1) where segment a-b crosses segment p-q.
void crossings(Vec2 a, Vec2 b, Vec2 p, Vec2 q, std::vector<double>* ts) {
  const double rx = b.x - a.x, ry = b.y - a.y, sx = q.x - p.x, sy = q.y - p.y;
  const double den = rx * sy - ry * sx;
  if (std::abs(den) < 1e-18) return;  // parallel: the midpoint tests settle it
  const double t = ((p.x - a.x) * sy - (p.y - a.y) * sx) / den;
  const double u = ((p.x - a.x) * ry - (p.y - a.y) * rx) / den;
  if (t > 0 && t < 1 && u >= -1e-12 && u <= 1 + 1e-12) ts->push_back(t);
}

/// Parameter spans of segment a-b inside polygon `poly` (even-odd rule, so any simple polygon).
Spans inside(Vec2 a, Vec2 b, const Poly& poly) {
  std::vector<double> ts{0, 1};
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    crossings(a, b, poly[j], poly[i], &ts);
  std::sort(ts.begin(), ts.end());
  Spans out;
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] < 1e-12) continue;
    if (!point_in_polygon(poly, lerp(a, b, 0.5 * (ts[k] + ts[k + 1])))) continue;
    if (!out.empty() && out.back().second >= ts[k] - 1e-12)
      out.back().second = ts[k + 1];
    else
      out.emplace_back(ts[k], ts[k + 1]);
  }
  return out;
}

/// `keep` less the union of `cut` (both spans of [0, 1]).
Spans subtract(Spans keep, Spans cut) {
  std::sort(cut.begin(), cut.end());
  for (const auto& [c0, c1] : cut) {
    Spans next;
    for (const auto& [k0, k1] : keep) {
      if (c1 <= k0 || c0 >= k1) {
        next.emplace_back(k0, k1);
        continue;
      }
      if (c0 > k0) next.emplace_back(k0, c0);
      if (c1 < k1) next.emplace_back(c1, k1);
    }
    keep.swap(next);
  }
  return keep;
}

void emit(Vec2 a, Vec2 b, const Spans& spans, std::vector<Segment2>* out) {
  for (const auto& [t0, t1] : spans)
    if (t1 - t0 > 1e-12) out->push_back({lerp(a, b, t0), lerp(a, b, t1)});
}

/// Boundary of `region` less the union of `covers`: the region's edges outside every cover, and
/// the covers' edges inside the region and outside the other covers.
/// `work` counts the segment-polygon tests.
void difference_boundary(const Poly& region, const std::vector<Poly>& all_covers,
                         std::vector<Segment2>* out, double* work) {
  std::vector<const Poly*> covers;
  const Box rb = box_of(region);
  for (const Poly& c : all_covers)
    if (c.size() >= 3 && rb.meets(box_of(c))) covers.push_back(&c);
  *work += static_cast<double>(region.size() + 4 * covers.size()) * (covers.size() + 1);
  for (std::size_t i = 0, j = region.size() - 1; i < region.size(); j = i++) {
    const Vec2 a = region[j], b = region[i];
    Spans cut;
    for (const Poly* c : covers)
      for (const auto& s : inside(a, b, *c)) cut.push_back(s);
    emit(a, b, subtract({{0.0, 1.0}}, cut), out);
  }
  for (std::size_t k = 0; k < covers.size(); ++k) {
    const Poly& c = *covers[k];
    for (std::size_t i = 0, j = c.size() - 1; i < c.size(); j = i++) {
      const Vec2 a = c[j], b = c[i];
      Spans cut;
      for (std::size_t m = 0; m < covers.size(); ++m)
        if (m != k)
          for (const auto& s : inside(a, b, *covers[m])) cut.push_back(s);
      emit(a, b, subtract(inside(a, b, region), cut), out);
    }
  }
}

/// A stroke segment's footprint: the capsule of radius r round a-b, its round ends replaced by
/// circumscribed half polygons (never inside the capsule's real edge, at most r * 2 % outside).
Poly capsule(Vec2 a, Vec2 b, double r) {
  double dx = b.x - a.x, dy = b.y - a.y;
  const double l = std::hypot(dx, dy);
  if (l > 0) {
    dx /= l;
    dy /= l;
  } else {
    dx = 1;
    dy = 0;
  }
  constexpr int n = 8;  // edges per half turn
  const double step = kPi / n, rr = r / std::cos(step / 2);
  const double base = std::atan2(dy, dx);
  Poly p;
  auto cap = [&](Vec2 c, double from) {
    p.push_back({c.x + r * std::cos(from), c.y + r * std::sin(from)});
    for (int j = 0; j < n; ++j) {
      const double t = from + (j + 0.5) * step;
      p.push_back({c.x + rr * std::cos(t), c.y + rr * std::sin(t)});
    }
    p.push_back({c.x + r * std::cos(from + kPi), c.y + r * std::sin(from + kPi)});
  };
  cap(b, base - kPi / 2);
  cap(a, base + kPi / 2);
  return p;
}

/// The scene's surface height at p: the table, the bars (`bars`: their outlines, in the
/// scene's order) and the tops of `objects` (those that may cover p; the terrain's rule, at any
/// point).
double surface(const Scene& s, const std::vector<Poly>& bars,
               const std::vector<const Object*>& objects, Vec2 p) {
  double h = 0;
  for (std::size_t k = 0; k < bars.size(); ++k) {
    const double t = s.electrodes.bars[k].thickness;
    if (t > h && point_in_polygon(bars[k], p)) h = t;
  }
  for (const Object* o : objects) {
    const double t = object_height_at(*o, p);
    if (t >= 0) h = std::max(h, o->z + t);
  }
  return h;
}

/// The stretches of edge a-b (a footprint edge, outward normal to its right for a
/// counter-clockwise outline) where the surface steps by more than `step`.
void walls_along(const Scene& s, const std::vector<Poly>& bars, Vec2 a, Vec2 b,
                 const std::vector<const Segment2*>& lines,
                 const std::vector<const Object*>& objects, bool sloped, double step,
                 std::vector<Segment2>* out) {
  const double l = std::hypot(b.x - a.x, b.y - a.y);
  if (!(l > 1e-12)) return;
  const Vec2 n{(b.y - a.y) / l, -(b.x - a.x) / l};
  std::vector<double> ts{0, 1};
  for (const Segment2* e : lines) crossings(a, b, e->a, e->b, &ts);
  std::sort(ts.begin(), ts.end());
  constexpr double eps = 1e-7;  // meters either side of the edge
  auto jump = [&](double t) {
    const Vec2 q = lerp(a, b, t);
    return std::abs(surface(s, bars, objects, {q.x + eps * n.x, q.y + eps * n.y}) -
                    surface(s, bars, objects, {q.x - eps * n.x, q.y - eps * n.y})) -
           step;
  };
  Spans wall;
  auto add = [&](double t0, double t1) {
    if (!wall.empty() && wall.back().second >= t0 - 1e-12)
      wall.back().second = t1;
    else
      wall.emplace_back(t0, t1);
  };
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    const double t0 = ts[k], t1 = ts[k + 1];
    if (t1 - t0 < 1e-12) continue;
    // Between crossings the same tops meet here; sloped tops make the step vary along the
    // edge, so it is sampled (8 pieces, the threshold crossing interpolated linearly).
    const int m = sloped ? 8 : 1;
    const double d = std::min(1e-9, (t1 - t0) / 4);
    double tp = t0 + d, jp = jump(tp);
    for (int j = 1; j <= m; ++j) {
      const double t = j == m ? t1 - d : t0 + (t1 - t0) * j / m, jt = jump(t);
      const double lo = j == 1 ? t0 : tp, hi = j == m ? t1 : t;
      if (jp > 0 && jt > 0)
        add(lo, hi);
      else if (jp > 0 || jt > 0) {
        const double x = tp + (t - tp) * jp / (jp - jt);
        if (jp > 0)
          add(lo, x);
        else
          add(x, hi);
      }
      tp = t;
      jp = jt;
    }
  }
  emit(a, b, wall, out);
}

void polygon_edges(const Poly& p, std::vector<Segment2>* out) {
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) out->push_back({p[j], p[i]});
}

}  // namespace

bool blocking_edges(const Scene& s, CircuitId circuit, double pixel, double budget,
                    std::vector<Segment2>* edges) {
  std::vector<Segment2>& out = *edges;
  out.clear();
  double work = 0;
  const PlannerParams& pp = s.planner;
  const Polarity own = circuit_polarity(circuit);
  for (const Electrode& e : s.electrodes.bars)
    if (e.polarity != own) {
      const auto c = electrode_corners(e);
      polygon_edges(Poly(c.begin(), c.end()), &out);
    }
  std::vector<Poly> covers;
  for (const Object& o : s.objects) covers.push_back(cover_rect(o, pp.insulation_height));
  for (const ForbiddenZone& z : s.zones) {
    const Poly poly = z.polygon();
    if (poly.size() >= 3) difference_boundary(poly, covers, &out, &work);
    if (work > budget) return false;
  }
  for (const InkStroke& st : s.strokes) {
    if (st.circuit == circuit) continue;
    for (std::size_t k = 0; k + 1 < st.points.size(); ++k) {
      const Vec3 a = st.points[k], b = st.points[k + 1];
      if (!std::isfinite(a.x + a.y + a.z + b.x + b.y + b.z)) continue;
      std::vector<Poly> over;
      for (const Object& o : s.objects)
        over.push_back(cover_rect(o, std::max(a.z, b.z) + pp.insulation_height));
      difference_boundary(capsule({a.x, a.y}, {b.x, b.y}, st.width / 2), over, &out, &work);
      work += static_cast<double>(s.objects.size());
      if (work > budget) return false;
    }
  }
  // Walls. The surface is continuous inside every footprint, so it steps only on footprint
  // edges; along an edge the tops that meet there change where other outlines or the kinks of
  // sloped tops (a ramp's deck ends, a prism's ridge) cross it.
  std::vector<Segment2> lines;
  std::vector<Poly> bars;
  for (const Electrode& e : s.electrodes.bars) {
    const auto c = electrode_corners(e);
    bars.emplace_back(c.begin(), c.end());
    polygon_edges(bars.back(), &lines);
  }
  std::vector<Box> boxes;  // per object: its footprint's box
  for (const Object& o : s.objects) {
    const double hl = object_length(o) / 2, hw = o.size.y / 2;
    const Poly foot = local_rect(o.pose, -hl, hl, -hw, hw);
    boxes.push_back(box_of(foot));
    polygon_edges(foot, &lines);
    if (o.kind == ObjectKind::Ramp)
      polygon_edges(local_rect(o.pose, -o.deck_length / 2, o.deck_length / 2, -hw, hw), &lines);
    if (o.kind == ObjectKind::Prism)
      lines.push_back({local_rect(o.pose, -hl, hl, 0, 0)[0], local_rect(o.pose, -hl, hl, 0, 0)[1]});
  }
  std::vector<Box> line_boxes;
  for (const Segment2& l : lines) line_boxes.push_back(box_of(std::array<Vec2, 2>{l.a, l.b}));
  const double step = pp.max_slope * pixel;
  std::vector<const Segment2*> near_lines;
  std::vector<const Object*> near_objects;
  auto outline_walls = [&](const Poly& p) {
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
      Box eb = box_of(std::array<Vec2, 2>{p[j], p[i]});
      eb.x0 -= 1e-6, eb.y0 -= 1e-6, eb.x1 += 1e-6, eb.y1 += 1e-6;
      near_lines.clear();
      near_objects.clear();
      bool sloped = false;
      for (std::size_t k = 0; k < lines.size(); ++k)
        if (eb.meets(line_boxes[k])) near_lines.push_back(&lines[k]);
      for (std::size_t k = 0; k < s.objects.size(); ++k)
        if (eb.meets(boxes[k])) {
          near_objects.push_back(&s.objects[k]);
          sloped = sloped || s.objects[k].kind != ObjectKind::Cuboid;
        }
      work += static_cast<double>(lines.size() + s.objects.size()) +
              static_cast<double>(near_lines.size() + 1) * (sloped ? 18 : 2) *
                  static_cast<double>(near_objects.size() + 4);
      if (work > budget) return false;
      walls_along(s, bars, p[j], p[i], near_lines, near_objects, sloped, step, &out);
    }
    return true;
  };
  for (const Poly& b : bars)
    if (!outline_walls(b)) return false;
  for (const Object& o : s.objects) {
    const double hl = object_length(o) / 2, hw = o.size.y / 2;
    if (!outline_walls(local_rect(o.pose, -hl, hl, -hw, hw))) return false;
    // Faces steeper than max_slope block where they are the surface: less the parts under
    // another object's top (at its lowest, so a sloped one hides no more than it does).
    std::vector<Poly> steep;
    if (o.kind == ObjectKind::Prism && hw > 0 && o.size.z / hw > pp.max_slope)
      steep.push_back(local_rect(o.pose, -hl, hl, -hw, hw));
    if (o.kind == ObjectKind::Ramp && o.slope_length > 0 &&
        o.size.z / o.slope_length > pp.max_slope) {
      steep.push_back(local_rect(o.pose, o.deck_length / 2, hl, -hw, hw));
      steep.push_back(local_rect(o.pose, -hl, -o.deck_length / 2, -hw, hw));
    }
    if (steep.empty()) continue;
    std::vector<Poly> hidden;
    for (const Object& other : s.objects) {
      if (&other == &o) continue;
      const double ol = object_length(other) / 2, ow = other.size.y / 2;
      const Poly foot = local_rect(other.pose, -ol, ol, -ow, ow);
      const double lowest = other.z + (other.kind == ObjectKind::Cuboid ? other.size.z : 0);
      for (const Poly& b : below_rects(o, lowest)) {
        Poly h = clip_convex(foot, b);
        if (h.size() >= 3) hidden.push_back(std::move(h));
      }
    }
    for (const Poly& f : steep) difference_boundary(f, hidden, &out, &work);
    if (work > budget) return false;
  }
  return true;
}

}  // namespace ink
