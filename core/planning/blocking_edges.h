#pragma once
// The real geometry a circuit's ink must keep clear of, as 2D line segments: the boundaries of
// the regions it may not cover and the walls it may not cross. The cost map decides free pixels
// by the exact distance from their centres to these edges, and straight segments by the exact
// distance from the segment (docs/planning.md, "Exact clearance").
//
// What blocks circuit C (the same rules as CostMap's raster, from the scene's own geometry):
//  - the other circuit's electrode bars (rectangles; the raster keeps them blocked under objects);
//  - forbidden zones, less the parts an object covers at insulation_height or more (an object's
//    top above that height is a rectangle of its footprint: all of a cuboid, the middle of a
//    prism, the deck and the upper slopes of a ramp);
//  - the other circuit's ink strokes (capsules of their width, as polygons circumscribing the
//    round ends), less the parts covered insulation_height above the stroke's highest point;
//  - walls: the stretches of footprint edges where the surface steps by more than max_slope x
//    one pixel (the raster's rule between neighbouring pixels), and whole faces steeper than
//    max_slope (a prism's flanks, a ramp's slopes).
// For a point outside every blocked region, the distance to the nearest edge is its distance to
// the blocked geometry.

#include <vector>

#include "core/scene/scene.h"

namespace ink {

struct Segment2 {
  Vec2 a, b;
};

/// Fills `edges` with the edges circuit `circuit` must keep clear of in `scene`; `pixel` (m)
/// sets the wall threshold (a step higher than max_slope * pixel is a wall). Gives up (false)
/// once the work (segment-polygon tests, surface samples) passes `budget`: scenes of many
/// overlapping items, whose outlines cross each other everywhere, fall back to the raster rule.
bool blocking_edges(const Scene& scene, CircuitId circuit, double pixel, double budget,
                    std::vector<Segment2>* edges);

}  // namespace ink
