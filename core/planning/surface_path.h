#pragma once
// Straight segments on the terrain surface: visibility over free pixels and 3D length.

#include <vector>

#include "core/planning/cost_map.h"

namespace ink {

/// Appends to `out` the pixels the straight segment between the centres of pixels a and b passes
/// through, in order, without a (both pixels at a corner crossing, so each step to the next is
/// a straight move between free pixels when the segment is free).
void segment_pixels(const CostMap& map, int a, int b, std::vector<int>* out);

/// Visits every pixel the straight segment between the centres of pixels a and b passes
/// through (both pixels at a corner crossing); true when a is free and each of them is free and
/// clear of the edges (not near()), or near() an edge, free or not, and the segment keeps the
/// clearance (segment_clear()). When `length`
/// is given and the segment is free, it receives the 3D surface length along the segment
/// (exact 2D length when every pixel on the way is flat at one height; otherwise integrated
/// over bilinear heights in steps of a quarter pixel).
/// a and b must be pixels of the map (0 <= a, b < cols * rows).
bool segment_free(const CostMap& map, int a, int b, double* length = nullptr);

/// segment_free() between any two points of the map (meters), for vertices off the pixel
/// centres (find_path_through_gaps()): the same test of every pixel the segment passes,
/// the ends' pixels included (an end's pixel passes when it is free and not near(), or near()
/// and the segment keeps the clearance); the length over the same bilinear heights.
bool segment_free(const CostMap& map, Vec2 a, Vec2 b, double* length = nullptr);

/// True when the straight segment between the centres of pixels a and b keeps clearance() from
/// every edge of the map (CostMap::edges(), exact; the edges near the pixels it crosses).
bool segment_clear(const CostMap& map, int a, int b);

/// A grid step between free pixels p and q (up to a knight's move) that keeps the clearance:
/// the exact test only when either end is tight().
bool step_clear(const CostMap& map, int p, int q);

/// 3D straight-line distance between two pixel centres on the surface (a lower bound of the
/// surface length between them).
double euclid3(const CostMap& map, int a, int b);

/// Turns pixel vertices into a 3D polyline that follows the surface (segments sampled every
/// half pixel, then simplified with a 0.2 mm tolerance).
std::vector<Vec3> surface_polyline(const CostMap& map, const std::vector<int>& vertices);
/// The same through points of the map (meters; heights bilinear, Terrain::height_at()).
std::vector<Vec3> surface_polyline(const CostMap& map, const std::vector<Vec2>& points);

/// Sum of 3D segment lengths of a polyline.
double polyline_length(const std::vector<Vec3>& pts);

}  // namespace ink
