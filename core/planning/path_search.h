#pragma once
// Path search on a CostMap: the paper's double-layer A*, an any-angle planner (A* pulled taut on
// the surface) and a slow dense-lattice reference used to verify both.

#include <cstddef>
#include <string>
#include <vector>

#include "core/planning/cost_map.h"
#include "core/util/progress.h"

namespace ink {

enum class PlannerKind {
  Paper,      ///< double-layer A* (paper, Sec. III-B): grooves, then grid A* between them
  AnyAngle,   ///< grid A* route pulled taut: straight free segments, 3D surface costs
  Reference,  ///< A* over all lattice moves up to 8 pixels long: near-optimal, slow
};

/// "paper", "anyangle" or "reference"; false for anything else.
bool parse_planner(const std::string& name, PlannerKind* kind);
const char* to_string(PlannerKind kind);

/// One planner as menus and help texts show it.
struct PlannerInfo {
  PlannerKind kind;
  const char* name;         ///< to_string(kind): what files and options take
  const char* label;        ///< for a person: "any-angle", "paper (double-layer A*)", ...
  const char* description;  ///< one line
};
/// Every planner, the default (anyangle) first: the one list the app's planner boxes and
/// inkctl's --planner help are built from.
const std::vector<PlannerInfo>& all_planners();

/// Outcome of one search.
struct PathSearch {
  enum class Status { Found, NoPath, Cancelled, Blocked };
  Status status = Status::NoPath;
  std::vector<int> vertices;  ///< pixel indices from start to goal (segment endpoints)
  /// When the path passes a gap narrower than the pixel centres open (find_path_through_gaps()):
  /// its vertices as points of the map (meters), start to goal; `vertices` is empty then.
  std::vector<Vec2> points;
  double cost = 0;           ///< 3D surface length the search computed, meters
  std::size_t expanded = 0;  ///< nodes expanded (for benchmarks)
  std::string reason;        ///< why there is no path
};

/// The 3D polyline on the surface through a found path's vertices (`points` when set, the pixel
/// `vertices` otherwise; surface_polyline()).
std::vector<Vec3> path_polyline(const CostMap& map, const PathSearch& path);

/// Searches from map.start() to map.goal(). `cancel` may be null.
PathSearch find_path(const CostMap& map, PlannerKind kind, const CancelToken* cancel = nullptr);

PathSearch find_path_anyangle(const CostMap& map, const CancelToken* cancel);
PathSearch find_path_paper(const CostMap& map, const CancelToken* cancel);
PathSearch find_path_reference(const CostMap& map, const CancelToken* cancel);

/// For a map whose free pixels do not join the electrodes (exact() maps only): a path through
/// gaps that only points off the pixel centres pass. Tried when the pixels that may hold a point
/// keeping the clearance (unblocked, not kDeep) join the electrodes: the route over them that
/// crosses the fewest non-free pixels marks the gaps; a graph of the free pixel centres (grid
/// steps) and of points round the corners of the edges near those gaps (a polygon
/// circumscribing each corner's clearance circle, so that its sides keep the clearance) is
/// searched by A* with 3D straight costs, and the result pulled taut over segment_free()
/// between points. A gap that fails is closed and the next one tried (at most a few). Found
/// with `points` set; otherwise NoPath (or Cancelled).
PathSearch find_path_through_gaps(const CostMap& map, const CancelToken* cancel);

/// For a path `found` over pixel centres that bends: where edges of the map pass each other
/// closer than the pixel centres open a gap but at least twice the clearance apart (within the
/// ellipse a shorter path could use), a visibility graph of the contacts, the path's bends and
/// points round those edges' ends (as find_path_through_gaps() places them) may pass the gap;
/// its path, pulled taut, when shorter (`points` set), `found` otherwise.
PathSearch shortcut_through_gaps(const CostMap& map, PathSearch found);

/// Largest relative excess of the reference lattice over a straight line, over all directions
/// (the reference length is at most (1 + this) times the true optimum in free space).
double reference_lattice_error();

}  // namespace ink
