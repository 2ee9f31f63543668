#pragma once
// Checks a plan before anything is sent: every point inside the workspace and reachable,
// z never below the surface under it minus a tolerance, speeds and flow within limits,
// and every generated G-code line within 79 characters.

#include <string>
#include <vector>

#include "core/program/drawing_plan.h"
#include "core/program/gcode_writer.h"
#include "core/terrain/terrain.h"

namespace ink {

/// Limits a plan must respect (SI units).
struct MotionLimits {
  double max_draw_speed = 0.05;      ///< m/s
  double max_approach_speed = 0.05;  ///< descend/lift/grasp moves, m/s
  double min_travel_height = 0.01;   ///< m
  double z_tolerance = 0.002;        ///< how far below the surface a point may lie, m
  double sample_step = 0.0025;       ///< spacing of the z checks along each segment, m
};

/// Most problems validate_plan() lists; one more entry then says how many were left out.
constexpr std::size_t kMaxPlanIssues = 50;

/// One problem: the plan field ("steps[3].points[7]") and why. A run of neighbouring stroke
/// points or samples with the same problem is one issue naming its extent.
struct PlanIssue {
  std::string field;   ///< JSON path in the plan, or "program.lines[i]"
  std::string reason;  ///< why it is refused
};

/// Validates against the terrain of the plan's scene as it is before each step (objects moved
/// by earlier pick/place steps). Empty result = valid.
std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const MotionLimits& limits = {},
                                     const ProgramOptions& program = {});

/// Validates every stroke against one given terrain (e.g. ink::build_terrain(plan.scene)).
std::vector<PlanIssue> validate_plan(const DrawingPlan& plan, const Terrain& terrain,
                                     const MotionLimits& limits = {},
                                     const ProgramOptions& program = {});

/// "field: reason" lines joined by newlines (control characters escaped: one line each).
std::string format_issues(const std::vector<PlanIssue>& issues);

}  // namespace ink
