#include "core/program/scene_replay.h"

#include <algorithm>
#include <cmath>

#include "core/scene/geometry2d.h"
#include "core/terrain/terrain.h"

namespace ink {
SceneReplay::SceneReplay(const Scene& start) : s_(start) {
  res_ = s_.workspace.resolution > 0 ? s_.workspace.resolution : 0.0025;
  cols_ = static_cast<int>(std::lround(s_.workspace.size_x / res_));
  rows_ = static_cast<int>(std::lround(s_.workspace.size_y / res_));
  cells_.resize(kGrid * kGrid);
  cell_w_ = s_.workspace.size_x > 0 ? s_.workspace.size_x / kGrid : 1;
  cell_h_ = s_.workspace.size_y > 0 ? s_.workspace.size_y / kGrid : 1;
  boxes_.resize(s_.objects.size());
  for (int i = 0; i < static_cast<int>(s_.objects.size()); ++i) {
    index_.emplace(s_.objects[i].id, i);  // keeps the first of equal ids, like find_object()
    update(i);
    grid_insert(i);
  }
  for (const Electrode& e : s_.electrodes.bars) {
    bars_.push_back(electrode_corners(e));
    Box b{1e300, 1e300, -1e300, -1e300};
    for (const Vec2& q : bars_.back()) {
      b.x0 = std::min(b.x0, q.x);
      b.y0 = std::min(b.y0, q.y);
      b.x1 = std::max(b.x1, q.x);
      b.y1 = std::max(b.y1, q.y);
    }
    bar_boxes_.push_back(b);
  }
}

int SceneReplay::cell_x(double x) const {
  const double c = std::floor(x / cell_w_);
  return c < 0 ? 0 : c >= kGrid - 1 ? kGrid - 1 : static_cast<int>(c);  // NaN ends up last
}

int SceneReplay::cell_y(double y) const {
  const double c = std::floor(y / cell_h_);
  return c < 0 ? 0 : c >= kGrid - 1 ? kGrid - 1 : static_cast<int>(c);
}

void SceneReplay::grid_insert(int i) {
  const Box& b = boxes_[i];
  for (int cy = cell_y(b.y0); cy <= cell_y(b.y1); ++cy)
    for (int cx = cell_x(b.x0); cx <= cell_x(b.x1); ++cx) cells_[cy * kGrid + cx].push_back(i);
}

void SceneReplay::grid_remove(int i) {
  const Box& b = boxes_[i];
  for (int cy = cell_y(b.y0); cy <= cell_y(b.y1); ++cy)
    for (int cx = cell_x(b.x0); cx <= cell_x(b.x1); ++cx) {
      std::vector<int>& c = cells_[cy * kGrid + cx];
      const auto it = std::find(c.begin(), c.end(), i);
      if (it != c.end()) c.erase(it);  // keep the order: equal heights resolve the same way
    }
}

int SceneReplay::find(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

void SceneReplay::update(int i) {
  Box b{1e300, 1e300, -1e300, -1e300};
  for (const Vec2& q : object_corners(s_.objects[i])) {
    b.x0 = std::min(b.x0, q.x);
    b.y0 = std::min(b.y0, q.y);
    b.x1 = std::max(b.x1, q.x);
    b.y1 = std::max(b.y1, q.y);
  }
  boxes_[i] = b;
}

double SceneReplay::surface_without(int skip, Vec2 p) const {
  double h = 0;
  for (int i : cells_[cell_y(p.y) * kGrid + cell_x(p.x)]) {
    if (i == skip) continue;
    const Box& b = boxes_[i];
    if (p.x < b.x0 || p.x > b.x1 || p.y < b.y0 || p.y > b.y1) continue;
    const Object& o = s_.objects[i];
    if (o.z + o.size.z <= h) continue;
    const double t = object_height_at(o, p);
    if (t >= 0) h = std::max(h, o.z + t);
  }
  return h;
}

bool SceneReplay::apply(const PickPlace& a) {
  const int idx = find(a.object);
  if (idx < 0) return false;
  Object& o = s_.objects[idx];
  grid_remove(idx);
  o.pose = a.place;
  update(idx);
  grid_insert(idx);
  double base = 0;
  for (const Vec2& c : object_corners(o)) base = std::max(base, surface_without(idx, c));
  base = std::max(base, surface_without(idx, {o.pose.x, o.pose.y}));
  o.z = base;
  if (!pixels_.empty()) pixels_ = {};  // clear() would walk every bucket on each move
  return true;
}

void SceneReplay::apply(const PlanStep& step) {
  if (step.kind == PlanStep::Kind::PickPlace) apply(step.pick_place);
}

float SceneReplay::pixel_height(int c, int r) const {
  // As build_terrain(): the highest of the table (0), the electrode bars and the objects whose
  // footprint holds the pixel centre.
  const Vec2 p{(c + 0.5) * res_, (r + 0.5) * res_};
  double h = 0;
  for (std::size_t k = 0; k < bars_.size(); ++k) {
    const Box& b = bar_boxes_[k];
    const double t = s_.electrodes.bars[k].thickness;
    if (t < h || p.x < b.x0 || p.x > b.x1 || p.y < b.y0 || p.y > b.y1) continue;
    if (point_in_polygon(std::vector<Vec2>(bars_[k].begin(), bars_[k].end()), p)) h = t;
  }
  return static_cast<float>(std::max(h, surface_without(-1, p)));
}

double SceneReplay::terrain_height_at(Vec2 p) {
  if (cols_ <= 0 || rows_ <= 0) return 0;
  auto px = [&](int c, int r) -> double {
    const long long key = static_cast<long long>(r) * cols_ + c;
    const auto it = pixels_.find(key);
    if (it != pixels_.end()) return it->second;
    const float h = pixel_height(c, r);
    pixels_.emplace(key, h);
    return h;
  };
  return interpolate_pixels(p, res_, cols_, rows_, px);  // Terrain::height_at()'s rule
}

}  // namespace ink
