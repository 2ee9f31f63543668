#include "core/planning/path_search.h"

#include "core/planning/surface_path.h"

namespace ink {

bool parse_planner(const std::string& name, PlannerKind* kind) {
  if (name == "paper")
    *kind = PlannerKind::Paper;
  else if (name == "anyangle")
    *kind = PlannerKind::AnyAngle;
  else if (name == "reference")
    *kind = PlannerKind::Reference;
  else
    return false;
  return true;
}

const char* to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::Paper:
      return "paper";
    case PlannerKind::AnyAngle:
      return "anyangle";
    case PlannerKind::Reference:
      return "reference";
  }
  return "?";
}

const std::vector<PlannerInfo>& all_planners() {
  static const std::vector<PlannerInfo> list = {
      {PlannerKind::AnyAngle, "anyangle", "any-angle",
       "grid route pulled taut: straight free segments, 3D surface costs (fast)"},
      {PlannerKind::Paper, "paper", "paper (double-layer A*)",
       "the paper's double-layer A*: grooves, then grid A* between them"},
      {PlannerKind::Reference, "reference", "reference (slow)",
       "A* over all lattice moves up to 8 pixels long: near-optimal, slow, for checking"}};
  return list;
}

std::vector<Vec3> path_polyline(const CostMap& map, const PathSearch& path) {
  return path.points.empty() ? surface_polyline(map, path.vertices)
                             : surface_polyline(map, path.points);
}

PathSearch find_path(const CostMap& map, PlannerKind kind, const CancelToken* cancel) {
  if (!map.problem().empty()) {
    PathSearch r;
    r.status = PathSearch::Status::Blocked;
    r.reason = map.problem();
    return r;
  }
  PathSearch r;
  if (map.connected()) {
    switch (kind) {
      case PlannerKind::Paper:
        r = find_path_paper(map, cancel);
        break;
      case PlannerKind::AnyAngle:
        r = shortcut_through_gaps(map, find_path_anyangle(map, cancel));
        break;
      case PlannerKind::Reference:
        r = find_path_reference(map, cancel);
        break;
    }
  }
  if (r.status != PathSearch::Status::NoPath) return r;
  // The pixel centres do not join the electrodes: a gap between them may still let the ink
  // through (any planner: the searches' vertices are pixel centres).
  const std::size_t expanded = r.expanded;
  const std::string reason = r.reason;
  r = find_path_through_gaps(map, cancel);
  r.expanded += expanded;
  if (r.status != PathSearch::Status::NoPath) return r;
  r.reason = !reason.empty() ? reason
                             : std::string("circuit ") + to_string(map.circuit()) +
                                   ": no path between the electrodes (walls, forbidden zones or "
                                   "the other circuit's ink cut them off)";
  return r;
}

}  // namespace ink
