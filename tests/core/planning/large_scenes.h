#pragma once
// The most expensive scenes within the documented limits (core/scene/scene_io.h), one per kind of
// content, for the test that they are handled and the benchmark that times them. Each fills every
// limit of its kind in the way that costs most: the largest raster, items as large as the table,
// polygons whose every edge spans every row, strokes as wide as allowed and as long as the table.
#include <cmath>
#include <string>

#include "core/scene/scene.h"
#include "core/scene/scene_io.h"

namespace ink::testing {

enum class LargeKind {
  Objects,       ///< kMaxItems cuboids, prisms and ramps, each covering the whole table
  RectZones,     ///< kMaxItems rectangular zones, each covering most of the table
  PolygonZones,  ///< kMaxItems zigzag polygons of kMaxPolygonPoints points across all rows
  Strokes,       ///< one stroke of kMaxStrokePoints points, 5 cm wide, corner to corner
  Maze,          ///< walls forcing a serpentine path over the whole table
};

inline const char* to_string(LargeKind k) {
  switch (k) {
    case LargeKind::Objects:
      return "objects";
    case LargeKind::RectZones:
      return "rect-zones";
    case LargeKind::PolygonZones:
      return "polygon-zones";
    case LargeKind::Strokes:
      return "strokes";
    case LargeKind::Maze:
      return "maze";
  }
  return "?";
}

/// A square table of `side_px` pixels a side, filled with the content of `kind`: 0.8 m wide (the
/// smallest pixels, most pixels per stroke), except the maze, on 1 mm pixels (below 1 mm the
/// 0.5 mm bars are walls, steeper than max_slope over one pixel, and hem their contacts in).
inline Scene large_scene(LargeKind kind, int side_px = kMaxRasterSide) {
  Scene s = make_empty_scene(false);
  const double size = kind == LargeKind::Maze ? side_px * 0.001 : 0.8;
  s.workspace.size_x = s.workspace.size_y = size;
  s.workspace.resolution = size / side_px;
  s.electrodes.bars = default_electrodes(s.workspace, false);
  const double eps = 1e-6;  // keep footprints strictly inside the table
  switch (kind) {
    case LargeKind::Objects:
      for (std::size_t i = 0; i < kMaxItems; ++i) {
        const double h = 0.001 + 0.03 * static_cast<double>(i) / kMaxItems;
        const Pose2 centre{size / 2, size / 2, 0};
        if (i % 3 == 2) {
          s.objects.push_back(make_ramp("o" + std::to_string(i), centre, size - 2 * eps, h,
                                        size / 2, size / 4 - eps));
        } else {
          Object o;
          o.id = "o" + std::to_string(i);
          o.kind = i % 3 == 0 ? ObjectKind::Cuboid : ObjectKind::Prism;
          o.pose = centre;
          o.size = {size - 2 * eps, size - 2 * eps, h};
          s.objects.push_back(o);
        }
      }
      break;
    case LargeKind::RectZones:
      for (std::size_t i = 0; i < kMaxItems; ++i) {
        ForbiddenZone z;
        z.id = "z" + std::to_string(i);
        z.center = {size / 2, size / 2, 0.3};  // rotated: the box is the whole table
        z.size = {0.5, 0.5};
        s.zones.push_back(z);
      }
      break;
    case LargeKind::PolygonZones:
      for (std::size_t i = 0; i < kMaxItems; ++i) {
        ForbiddenZone z;
        z.id = "p" + std::to_string(i);
        z.shape = ZoneShape::Polygon;
        // A comb: every edge runs from the bottom row to the top one, so every row crosses
        // every edge; the teeth lie between the electrodes so the circuits stay plannable.
        for (std::size_t k = 0; k < kMaxPolygonPoints; ++k) {
          const double x = std::round(1e4 * (0.15 + 0.5 * k / kMaxPolygonPoints)) / 1e4;
          z.points.push_back({x, k % 2 ? size - 0.001 : 0.001});
        }
        s.zones.push_back(z);
      }
      break;
    case LargeKind::Strokes: {
      // One stroke (the most segments: points less strokes), corner to corner and back.
      InkStroke st;
      st.circuit = CircuitId::B;
      st.width = 0.05;
      for (std::size_t k = 0; k < kMaxStrokePoints; ++k)
        st.points.push_back({k % 2 ? size - eps : eps, k % 2 ? eps : size - eps, 0});
      s.strokes.push_back(st);
      break;
    }
    case LargeKind::Maze: {
      // Thin walls from alternate sides, each leaving a gap at the other end: the circuits must
      // wind through every corridor.
      const int walls = 16;
      for (int w = 0; w < walls; ++w) {
        Object o;
        o.id = "wall" + std::to_string(w);
        o.kind = ObjectKind::Cuboid;
        const double x = size * (0.125 + 0.75 * (w + 0.5) / walls), len = size * 0.85;
        o.pose = {x, w % 2 ? size - len / 2 - eps : len / 2 + eps, 0};
        o.size = {0.002, len, 0.03};
        s.objects.push_back(o);
      }
      break;
    }
  }
  return s;
}

}  // namespace ink::testing
