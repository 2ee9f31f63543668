#include "widgets/scene_edit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/scene/scene_io.h"

namespace ink::widgets {
namespace {

/// Parses "prefix[N]" at the start of `s`; returns N or -1.
int index_after(const std::string& s, const std::string& prefix) {
  if (s.compare(0, prefix.size(), prefix) != 0 || s.size() <= prefix.size() ||
      s[prefix.size()] != '[')
    return -1;
  std::size_t i = prefix.size() + 1;
  int n = 0;
  bool digits = false;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    n = n * 10 + (s[i] - '0');
    if (n > 1000000) return -1;
    ++i;
    digits = true;
  }
  return digits && i < s.size() && s[i] == ']' ? n : -1;
}

Vec2 centroid(const std::vector<Vec2>& pts) {
  Vec2 c;
  for (const auto& p : pts) c.x += p.x, c.y += p.y;
  if (!pts.empty()) c.x /= pts.size(), c.y /= pts.size();
  return c;
}

Vec2 rotate_about(Vec2 p, Vec2 c, double a) {
  const double cs = std::cos(a), sn = std::sin(a);
  const double u = p.x - c.x, v = p.y - c.y;
  return {c.x + cs * u - sn * v, c.y + sn * u + cs * v};
}

/// Yaw kept in (-pi, pi].
double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

bool item_for_field(const std::string& field, ItemRef* item) {
  int n;
  if ((n = index_after(field, "objects")) >= 0) {
    *item = {ItemKind::Object, n};
  } else if ((n = index_after(field, "forbidden_zones")) >= 0) {
    *item = {ItemKind::Zone, n};
  } else if ((n = index_after(field, "electrodes.bars")) >= 0) {
    *item = {ItemKind::Electrode, n};
  } else if ((n = index_after(field, "ink_strokes")) >= 0) {
    *item = {ItemKind::Stroke, n};
  } else if (field.compare(0, 10, "waste_zone") == 0) {
    *item = {ItemKind::Waste, 0};
  } else {
    return false;
  }
  return true;
}

bool oracle_item_for_field(const Scene& scene, const std::string& field, ItemRef* item) {
  const int step = index_after(field, "task.oracle");
  if (step < 0 || step >= static_cast<int>(scene.task.oracle.size())) return false;
  const int i = scene.find_object(scene.task.oracle[static_cast<std::size_t>(step)].object);
  if (i < 0) return false;
  *item = {ItemKind::Object, i};
  return true;
}

std::string field_of_item(const ItemRef& item) {
  const std::string i = "[" + std::to_string(item.index) + "]";
  switch (item.kind) {
    case ItemKind::Object:
      return "objects" + i;
    case ItemKind::Zone:
      return "forbidden_zones" + i;
    case ItemKind::Electrode:
      return "electrodes.bars" + i;
    case ItemKind::Stroke:
      return "ink_strokes" + i;
    case ItemKind::Waste:
      return "waste_zone";
  }
  return {};
}

bool item_exists(const Scene& s, const ItemRef& it) {
  if (it.index < 0) return false;
  const auto i = static_cast<std::size_t>(it.index);
  switch (it.kind) {
    case ItemKind::Object:
      return i < s.objects.size();
    case ItemKind::Zone:
      return i < s.zones.size();
    case ItemKind::Electrode:
      return i < s.electrodes.bars.size();
    case ItemKind::Stroke:
      return i < s.strokes.size();
    case ItemKind::Waste:
      return it.index == 0 && s.waste.has_value();
  }
  return false;
}

std::vector<ItemRef> all_items(const Scene& s) {
  std::vector<ItemRef> out;
  for (std::size_t i = 0; i < s.zones.size(); ++i) out.push_back({ItemKind::Zone, int(i)});
  for (std::size_t i = 0; i < s.objects.size(); ++i) out.push_back({ItemKind::Object, int(i)});
  for (std::size_t i = 0; i < s.electrodes.bars.size(); ++i)
    out.push_back({ItemKind::Electrode, int(i)});
  if (s.waste) out.push_back({ItemKind::Waste, 0});
  return out;
}

Vec2 item_position(const Scene& s, const ItemRef& it) {
  if (!item_exists(s, it)) return {};
  switch (it.kind) {
    case ItemKind::Object:
      return {s.objects[it.index].pose.x, s.objects[it.index].pose.y};
    case ItemKind::Zone: {
      const auto& z = s.zones[it.index];
      return z.shape == ZoneShape::Rect ? Vec2{z.center.x, z.center.y} : centroid(z.points);
    }
    case ItemKind::Electrode:
      return s.electrodes.bars[it.index].center;
    case ItemKind::Stroke: {
      std::vector<Vec2> p;
      for (const auto& q : s.strokes[it.index].points) p.push_back({q.x, q.y});
      return centroid(p);
    }
    case ItemKind::Waste:
      return {(s.waste->min.x + s.waste->max.x) / 2, (s.waste->min.y + s.waste->max.y) / 2};
  }
  return {};
}

double item_yaw(const Scene& s, const ItemRef& it) {
  if (!item_exists(s, it)) return 0;
  switch (it.kind) {
    case ItemKind::Object:
      return s.objects[it.index].pose.yaw;
    case ItemKind::Zone:
      return s.zones[it.index].shape == ZoneShape::Rect ? s.zones[it.index].center.yaw : 0;
    case ItemKind::Electrode:
      return s.electrodes.bars[it.index].yaw;
    default:
      return 0;
  }
}

std::vector<Vec2> item_outline(const Scene& s, const ItemRef& it) {
  if (!item_exists(s, it)) return {};
  switch (it.kind) {
    case ItemKind::Object: {
      const auto c = object_corners(s.objects[it.index]);
      return {c.begin(), c.end()};
    }
    case ItemKind::Zone:
      return s.zones[it.index].polygon();
    case ItemKind::Electrode: {
      const auto c = electrode_corners(s.electrodes.bars[it.index]);
      return {c.begin(), c.end()};
    }
    case ItemKind::Stroke: {
      std::vector<Vec2> p;
      for (const auto& q : s.strokes[it.index].points) p.push_back({q.x, q.y});
      return p;
    }
    case ItemKind::Waste: {
      const auto& w = *s.waste;
      return {{w.min.x, w.min.y}, {w.max.x, w.min.y}, {w.max.x, w.max.y}, {w.min.x, w.max.y}};
    }
  }
  return {};
}

std::string item_name(const Scene& s, const ItemRef& it) {
  if (!item_exists(s, it)) return "(none)";
  switch (it.kind) {
    case ItemKind::Object:
      return std::string(to_string(s.objects[it.index].kind)) + " \"" + s.objects[it.index].id +
             "\"";
    case ItemKind::Zone:
      return "forbidden zone \"" + s.zones[it.index].id + "\"";
    case ItemKind::Electrode: {
      const auto& e = s.electrodes.bars[it.index];
      return std::string(e.side == Side::Robot ? "robot " : "power ") +
             (e.polarity == Polarity::Positive ? "+" : "-") + " electrode";
    }
    case ItemKind::Stroke:
      return std::string("ink stroke ") + to_string(s.strokes[it.index].circuit);
    case ItemKind::Waste:
      return "waste zone";
  }
  return {};
}

Scene move_items(const Scene& scene, const std::vector<ItemRef>& items, double dx, double dy) {
  Scene s = scene;
  for (const auto& it : items) {
    if (!item_exists(s, it)) continue;
    switch (it.kind) {
      case ItemKind::Object:
        s.objects[it.index].pose.x += dx;
        s.objects[it.index].pose.y += dy;
        break;
      case ItemKind::Zone: {
        auto& z = s.zones[it.index];
        z.center.x += dx;
        z.center.y += dy;
        for (auto& p : z.points) p.x += dx, p.y += dy;
        break;
      }
      case ItemKind::Electrode:
        s.electrodes.bars[it.index].center.x += dx;
        s.electrodes.bars[it.index].center.y += dy;
        break;
      case ItemKind::Stroke:
        for (auto& p : s.strokes[it.index].points) p.x += dx, p.y += dy;
        break;
      case ItemKind::Waste:
        s.waste->min.x += dx, s.waste->max.x += dx;
        s.waste->min.y += dy, s.waste->max.y += dy;
        break;
    }
  }
  return s;
}

Scene rotate_items(const Scene& scene, const std::vector<ItemRef>& items, double dyaw) {
  Scene s = scene;
  for (const auto& it : items) {
    if (!item_exists(s, it)) continue;
    switch (it.kind) {
      case ItemKind::Object:
        s.objects[it.index].pose.yaw = wrap(s.objects[it.index].pose.yaw + dyaw);
        break;
      case ItemKind::Zone: {
        auto& z = s.zones[it.index];
        if (z.shape == ZoneShape::Rect) {
          z.center.yaw = wrap(z.center.yaw + dyaw);
        } else {
          const Vec2 c = centroid(z.points);
          for (auto& p : z.points) p = rotate_about(p, c, dyaw);
        }
        break;
      }
      case ItemKind::Electrode:
        s.electrodes.bars[it.index].yaw = wrap(s.electrodes.bars[it.index].yaw + dyaw);
        break;
      default:
        break;
    }
  }
  return s;
}

bool deletable(const std::vector<ItemRef>& items) {
  return std::any_of(items.begin(), items.end(),
                     [](const ItemRef& r) { return r.kind != ItemKind::Electrode; });
}

Scene delete_items(const Scene& scene, const std::vector<ItemRef>& items) {
  Scene s = scene;
  std::set<int> objs, zones, strokes;
  for (const auto& it : items) {
    if (!item_exists(scene, it)) continue;
    if (it.kind == ItemKind::Object) objs.insert(it.index);
    if (it.kind == ItemKind::Zone) zones.insert(it.index);
    if (it.kind == ItemKind::Stroke) strokes.insert(it.index);
    if (it.kind == ItemKind::Waste) s.waste.reset();
  }
  std::set<std::string> gone;
  for (auto i = objs.rbegin(); i != objs.rend(); ++i) {
    gone.insert(s.objects[*i].id);
    s.objects.erase(s.objects.begin() + *i);
  }
  for (auto i = zones.rbegin(); i != zones.rend(); ++i) s.zones.erase(s.zones.begin() + *i);
  for (auto i = strokes.rbegin(); i != strokes.rend(); ++i) s.strokes.erase(s.strokes.begin() + *i);
  auto& oracle = s.task.oracle;
  oracle.erase(std::remove_if(oracle.begin(), oracle.end(),
                              [&](const OracleAction& a) { return gone.count(a.object) > 0; }),
               oracle.end());
  return s;
}

std::string unique_object_id(const Scene& s, const std::string& stem) {
  for (int n = 1;; ++n) {
    const std::string id = stem + std::to_string(n);
    if (s.find_object(id) < 0) return id;
  }
}

std::string unique_zone_id(const Scene& s, const std::string& stem) {
  for (int n = 1;; ++n) {
    const std::string id = stem + std::to_string(n);
    if (std::none_of(s.zones.begin(), s.zones.end(),
                     [&](const ForbiddenZone& z) { return z.id == id; }))
      return id;
  }
}

Object default_object(const Scene& s, ObjectKind kind, Vec2 at) {
  switch (kind) {
    case ObjectKind::Ramp: {
      Object o = make_ramp(unique_object_id(s, "ramp"), {at.x, at.y, 0}, 0.06, 0.02, 0.04, 0.04);
      o.color = {120, 170, 110};
      return o;
    }
    case ObjectKind::Prism: {
      Object o;
      o.id = unique_object_id(s, "prism");
      o.kind = ObjectKind::Prism;
      o.pose = {at.x, at.y, 0};
      o.size = {0.08, 0.04, 0.03};
      o.color = {210, 170, 60};
      return o;
    }
    case ObjectKind::Cuboid:
      break;
  }
  Object o;
  o.id = unique_object_id(s, "box");
  o.kind = ObjectKind::Cuboid;
  o.pose = {at.x, at.y, 0};
  o.size = {0.05, 0.05, 0.05};
  return o;
}

ForbiddenZone default_zone(const Scene& s, Vec2 at) {
  ForbiddenZone z;
  z.id = unique_zone_id(s, "zone");
  z.shape = ZoneShape::Rect;
  z.center = {at.x, at.y, 0};
  z.size = {0.06, 0.10};
  return z;
}

WasteZone default_waste(Vec2 at) {
  WasteZone w;
  w.min = {at.x - 0.06, at.y - 0.06};
  w.max = {at.x + 0.06, at.y + 0.06};
  return w;
}

std::string items_to_fragment(const Scene& scene, const std::vector<ItemRef>& items) {
  Scene f = scene;
  f.objects.clear();
  f.zones.clear();
  f.strokes.clear();
  f.task = TaskInfo{};
  f.name = "clipboard";
  f.description.clear();
  std::vector<ItemRef> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& it : sorted) {
    if (!item_exists(scene, it)) continue;
    if (it.kind == ItemKind::Object) f.objects.push_back(scene.objects[it.index]);
    if (it.kind == ItemKind::Zone) f.zones.push_back(scene.zones[it.index]);
  }
  return serialize_scene(f);
}

namespace {
/// Appends objects and zones of `src` to `s` with fresh ids, offset by (dx, dy).
Scene append_items(const Scene& scene, const std::vector<Object>& objs,
                   const std::vector<ForbiddenZone>& zones, double dx, double dy,
                   std::vector<ItemRef>* added) {
  Scene s = scene;
  if (added) added->clear();
  for (Object o : objs) {
    std::string stem = o.id;
    while (!stem.empty() && std::isdigit(static_cast<unsigned char>(stem.back()))) stem.pop_back();
    if (stem.empty()) stem = "object";
    o.id = s.find_object(o.id) < 0 ? o.id : unique_object_id(s, stem);
    o.pose.x += dx;
    o.pose.y += dy;
    s.objects.push_back(o);
    if (added) added->push_back({ItemKind::Object, int(s.objects.size()) - 1});
  }
  for (ForbiddenZone z : zones) {
    z.id = unique_zone_id(s, "zone");
    z.center.x += dx;
    z.center.y += dy;
    for (auto& p : z.points) p.x += dx, p.y += dy;
    s.zones.push_back(z);
    if (added) added->push_back({ItemKind::Zone, int(s.zones.size()) - 1});
  }
  return s;
}
}  // namespace

Scene paste_fragment(const Scene& scene, const std::string& fragment, double dx, double dy,
                     std::vector<ItemRef>* added) {
  const Scene f = parse_scene(fragment, "clipboard");
  return append_items(scene, f.objects, f.zones, dx, dy, added);
}

Scene duplicate_items(const Scene& scene, const std::vector<ItemRef>& items, double dx, double dy,
                      std::vector<ItemRef>* added) {
  std::vector<Object> objs;
  std::vector<ForbiddenZone> zones;
  std::vector<ItemRef> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& it : sorted) {
    if (!item_exists(scene, it)) continue;
    if (it.kind == ItemKind::Object) objs.push_back(scene.objects[it.index]);
    if (it.kind == ItemKind::Zone) zones.push_back(scene.zones[it.index]);
  }
  return append_items(scene, objs, zones, dx, dy, added);
}

}  // namespace ink::widgets
