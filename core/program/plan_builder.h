#pragma once
// Scene + pick-and-place actions -> DrawingPlan, by the paper's episode rule
// (core/planning/episode.h): the pick-and-place steps in order, then the two circuits as ink
// strokes; with inverted electrodes circuit A is drawn one step before the last action.
// Also the plan summary the approval widget and `inkctl program` show (lengths, ink, resistance,
// estimated duration) and the approval record (name, time, hash) kept in the plan file.
// Plain C++, no Qt. Units: SI.

#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/program/drawing_plan.h"
#include "core/program/gcode_writer.h"
#include "core/program/plan_validation.h"
#include "core/scene/action_list.h"
#include "core/util/progress.h"

namespace ink {

/// Knobs of the plan builder.
struct PlanBuilderOptions {
  PlannerKind planner = PlannerKind::AnyAngle;  ///< ink path planner
  double draw_speed = 0.02;                     ///< tracing speed of every stroke, m/s
  double flow = 0.5;                            ///< pump rate, fraction (0, 1] of its maximum
  double travel_height = 0.05;                  ///< DrawingPlan::travel_height, m
  double approach_speed = 0.01;                 ///< DrawingPlan::approach_speed, m/s
};

/// How a build ended (expected outcomes, not exceptions).
enum class PlanBuildStatus {
  Ok,            ///< a plan with every feasible circuit as a stroke
  NoCircuit,     ///< the steps are valid but neither circuit has a path (plan has no stroke)
  BadAction,     ///< an action names no object / picks where no movable object is
  InvalidScene,  ///< validate_scene found problems
  Cancelled,     ///< the cancel token was set
};
/// Name of a status ("ok", "no-circuit"...).
const char* to_string(PlanBuildStatus s);

/// Outcome of build_plan().
struct PlanBuildResult {
  PlanBuildStatus status = PlanBuildStatus::Ok;  ///< how it ended
  DrawingPlan plan;                              ///< the plan (meaningful for Ok and NoCircuit)
  CircuitPlan circuits[2];                       ///< A and B as planned when drawn
  int stroke_step[2] = {-1, -1};      ///< index in plan.steps of each circuit's stroke, -1 if none
  double total_reward = 0;            ///< weighted paper reward of the episode
  std::vector<std::string> messages;  ///< "field: reason" lines (problems and notes)
};

/// Which object a pick pose grasps in `scene`: the movable object whose footprint contains
/// (pick.x, pick.y) with the highest top; -1 when there is none.
int object_at_pick(const Scene& scene, const Pose2& pick);

/// Object moves of an `inkctl sim --actions` list (gripper pick pose, gripper place pose each),
/// applied in order from `scene`: the object under each pick, moved rigidly with the gripper
/// (its new pose = place * pick^-1 * old pose). Throws ink::Error("actions", "actions[i].pick",
/// reason) when a pick grasps nothing.
/// An action naming its object (Action::object) moves that object; an empty one moves the
/// object under the pick. Action lists are read by core/scene/action_list.h.
std::vector<OracleAction> moves_from_actions(const Scene& scene,
                                             const std::vector<Action>& actions);

/// Builds the plan of `scene` with object moves `moves` (the scene's task.oracle, or
/// moves_from_actions()). The plan's scene is `scene` itself (before the first step); each
/// pick/place step grasps the object at its pose before that step and puts it at the move's
/// place pose. `progress` gets a fraction and a step name; `cancel` may be null.
PlanBuildResult build_plan(const Scene& scene, const std::vector<OracleAction>& moves,
                           const PlanBuilderOptions& options = {},
                           const CancelToken* cancel = nullptr, const ProgressFn& progress = {});

/// Duration model of estimate_duration() (the emulator's defaults; tune for a real rig).
struct DurationModel {
  double rapid_speed = 0.1;    ///< G0 travel, m/s (GRBL $110-$112 = 6000 mm/min)
  double gripper_s = 0.5;      ///< each M101/M102 (close/open) and M100 (yaw) command, s
  double pump_switch_s = 0.1;  ///< each pump M3/M5 (the arm waits for Idle first), s
};

/// Estimated seconds of a machine program: each G0/G1 segment's length over its speed (G1 at
/// its modal F, G0 at the rapid speed), plus the fixed times of the model.
double estimate_duration(const MachineProgram& program, const DurationModel& model = {});

/// One moment of the tool's motion through a program (for previews and animations).
struct MotionKey {
  double t = 0;          ///< seconds from the program's start (estimate_duration's model)
  Vec3 tool;             ///< tool point, meters (world frame)
  double yaw = 0;        ///< gripper yaw (M100), radians
  bool closed = false;   ///< gripper closed (M101) - holding the step's object
  bool pumping = false;  ///< the pump runs
  int step = -1;         ///< plan step of the line that leads here, -1 for preamble/postamble
  int ink_points = 0;    ///< stroke steps: points of the stroke reached with the pump on
  long line = -1;        ///< program line that leads here
};

/// The tool's path through a program as keys at the end of each motion or state change
/// (the tool moves in straight lines between keys). The first key is the first full
/// X Y Z position; a G-code line that only sets Z starts from the last key's X Y.
std::vector<MotionKey> plan_motion(const MachineProgram& program, const DurationModel& model = {});

/// One step of a plan summary.
struct StepSummary {
  PlanStep::Kind kind = PlanStep::Kind::Stroke;  ///< the step's kind
  std::string title;      ///< "pick prism (300.0, 335.0) mm 73.4 deg -> place ...", "stroke A"
  double length = 0;      ///< stroke: 3D polyline length, m
  double ink_volume = 0;  ///< stroke: length * ink width * wet thickness, m^3
  double resistance = 0;  ///< stroke: sheet resistance * length / ink width, ohm
  double seconds = 0;     ///< estimated duration of the step's program lines, s
  int first_line = -1;    ///< first program line of the step, -1 if none
  int line_count = 0;     ///< program lines of the step
};

/// What an operator reads before approving a plan.
struct PlanSummary {
  std::vector<StepSummary> steps;     ///< one per plan step
  double ink_length = 0;              ///< all strokes, m
  double ink_volume = 0;              ///< all strokes, m^3
  double seconds = 0;                 ///< whole program, s
  std::string hash;                   ///< plan_hash()
  MachineProgram program;             ///< make_program() for the options (empty when it threw)
  std::vector<PlanIssue> problems;    ///< validate_plan() (plus a make_program failure)
  std::vector<std::string> warnings;  ///< near the reach limit, low travel clearance
};

/// Summarizes a plan for a rig: program, validation, per-step figures, warnings. Never throws
/// for a bad plan (a make_program error becomes a problem).
PlanSummary summarize_plan(const DrawingPlan& plan, const ProgramOptions& program = {},
                           const DurationModel& model = {});

/// Approval of a plan as it is now.
enum class ApprovalState {
  Unapproved,  ///< approval.hash empty
  Valid,       ///< approval.hash == plan_hash(plan)
  Stale,       ///< approved, but the plan changed since (hash differs)
};
/// Name of a state ("unapproved", "valid", "stale").
const char* to_string(ApprovalState s);
/// The approval state of a plan.
ApprovalState approval_state(const DrawingPlan& plan);
/// Records that `by` approved the plan at `at` (ISO 8601 UTC; empty = now): approval.hash =
/// plan_hash(plan). Throws ink::Error("plan", "approval.by", ...) for an empty or over-long name
/// or one with control characters.
void approve_plan(DrawingPlan* plan, const std::string& by, const std::string& at = {});
/// The current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now_iso8601();

}  // namespace ink
