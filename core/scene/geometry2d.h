#pragma once
// Small 2D geometry helpers shared by validation, terrain and generators.

#include <array>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// True when two convex polygons (4 corners each) overlap with positive area.
bool convex_overlap(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b);
/// True when segments p0-p1 and q0-q1 intersect (proper or touching).
bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);
/// Point in a simple polygon (even-odd rule).
bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p);
/// Distance from p to segment a-b.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);
/// Smallest distance between segments a0-a1 and b0-b1 (0 when they touch or cross).
double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);

}  // namespace ink
