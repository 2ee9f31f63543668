#pragma once
// A drawing plan: the ordered pick/place actions and ink strokes an operator approves, together
// with the scene they were planned on (needed to check z against the terrain).
// Units: SI (meters, radians, m/s). File format: plan_io.h; G-code: gcode_writer.h.

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// Move object `object` from pose `pick` to pose `place` (both in the world frame).
struct PickPlace {
  std::string object;  ///< id of the scene object to move
  Pose2 pick;          ///< where the gripper grasps it (x, y, yaw)
  Pose2 place;         ///< where it is put down
  std::string extra;   ///< unknown JSON fields, kept verbatim for round trips  ///< unknown JSON
                       ///< fields, kept verbatim for round trips
};

/// One ink stroke: a 3D polyline on the surface, traced at `speed` while pumping at `flow`.
struct InkTrace {
  std::string circuit;       ///< "A", "B" or empty
  double speed = 0.01;       ///< tracing speed, m/s
  double flow = 0.5;         ///< pump rate as a fraction (0, 1] of the pump's maximum
  std::vector<Vec3> points;  ///< >= 2 points, meters, z on the surface
  std::string extra;         ///< unknown JSON fields
};

/// One step of a plan: either a pick/place or a stroke.
struct PlanStep {
  /// Which of the two members is meaningful.
  enum class Kind { PickPlace, Stroke };
  Kind kind = Kind::Stroke;  ///< the step's kind
  PickPlace pick_place;      ///< valid when kind == PickPlace
  InkTrace stroke;           ///< valid when kind == Stroke
};

/// Who approved the plan and the hash they approved (not part of the hash itself).
struct Approval {
  std::string hash;   ///< plan_hash() at approval time, 64 hex characters; empty = unapproved
  std::string by;     ///< operator name
  std::string at;     ///< ISO 8601 time
  std::string extra;  ///< unknown JSON fields
};

/// The whole plan file.
struct DrawingPlan {
  static constexpr const char* kFormat = "inkstudio-plan";  ///< value of "format"
  static constexpr int kVersion = 1;                        ///< value of "version"

  std::string name;              ///< free text
  Scene scene;                   ///< the scene before the first step
  double travel_height = 0.05;   ///< clearance for travel moves above the start / the surface, m
  double approach_speed = 0.01;  ///< descend/lift/grasp moves near the surface (G1), m/s;
                                 ///< travel moves are G0 at the machine's rapid rate
  std::vector<PlanStep> steps;
  Approval approval;  ///< filled in by the approval widget / tools, excluded from the hash
  std::string extra;  ///< unknown top-level fields
};

/// The scene after applying the pick/place steps before step index `step` (objects moved to
/// their place pose, resting on the surface under them). Costs `step` moves: to walk a whole
/// plan, advance one ink::SceneReplay (plan_scene.h) instead of calling this for every step.
Scene scene_before_step(const DrawingPlan& plan, std::size_t step);

}  // namespace ink
