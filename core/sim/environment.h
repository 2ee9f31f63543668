#pragma once
// The episode API (gym-like): reset(scene or task, seed) -> Observation,
// step(Action) -> {Observation, reward, done, info}. Steps per episode = the scene's
// pick-and-place steps (movable objects). Circuits are planned and drawn by the paper's rule:
// with inverted electrodes circuit A one step before the last action (right after the
// second-to-last action, or in reset() for a one-step episode, so the observation the last
// action is chosen from shows A's ink), otherwise both after all actions; the reward is the
// planner's total (paper reward) when the episode ends.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/scene/action_list.h"
#include "core/sim/observer.h"
#include "core/sim/pick_place.h"
#include "core/sim/sim_world.h"

namespace ink {

/// What a step reports besides observation and reward.
struct StepInfo {
  int step = 0;  ///< index of the action just executed (0-based)
  PrimitiveStatus pick = PrimitiveStatus::Ok;
  PrimitiveStatus place = PrimitiveStatus::Ok;
  std::vector<CircuitPlan> drawn;  ///< circuits planned and drawn during this step
  double total_reward = 0;         ///< weighted reward of the circuits (final step only)
  /// With EnvironmentOptions::observe_with_arm: the world seen when the fingers closed on the
  /// object, arm drawn (no images when the pick closed on nothing).
  Observation grasp_observation;
};

/// Result of step().
struct StepResult {
  Observation observation;
  double reward = 0;
  bool done = false;
  StepInfo info;
};

/// Environment settings.
struct EnvironmentOptions {
  std::string urdf;  ///< robot URDF; empty = the bundled j2n6s200
  PlannerKind planner = PlannerKind::AnyAngle;
  DepthNoise depth_noise;  ///< camera depth noise (seeded by the episode seed)
  PickPlaceParams pick_place;
  SimOptions sim;
  /// How the gripper holds objects: the paper's fixed constraint, or motor-driven fingers by
  /// contact and friction (sets SimOptions::contact_fingers of each episode's world).
  GraspMode grasp = GraspMode::Constraint;
  /// Pictures: every observation draws the arm (at home it stays outside the fused workspace
  /// but shows in the camera images), and each step also observes the moment of the grasp.
  bool observe_with_arm = false;
};

/// A simulated episode of the rig.
class Environment {
 public:
  /// Loads the robot (throws ink::Error if the URDF or a mesh is invalid).
  explicit Environment(EnvironmentOptions options = {});
  ~Environment();

  /// Starts an episode on a copy of `scene`; `seed` drives the camera noise.
  Observation reset(const Scene& scene, std::uint64_t seed);
  /// Starts an episode of a paper task generated from `seed` (core/scene task generators,
  /// scored by the planner). Throws std::invalid_argument for an unknown task.
  Observation reset(const std::string& task, std::uint64_t seed);
  /// Executes one pick-and-place action; the episode is done after episode_steps() actions.
  /// A failed primitive still counts as a step (the info says why).
  StepResult step(const Action& action);

  /// The current world (valid after reset()).
  const SimWorld& world() const { return *world_; }
  /// The world read back into a scene spec.
  Scene scene() const { return world_->to_scene(); }
  /// The spec the episode started from.
  const Scene& initial_scene() const { return initial_; }
  /// Actions in this episode, and how many were taken.
  int episode_steps() const { return steps_total_; }
  int steps_taken() const { return steps_taken_; }
  /// Circuits drawn by reset() (inverted electrodes in a one-step episode: circuit A, before
  /// the first observation); empty otherwise.
  const std::vector<CircuitPlan>& drawn_at_reset() const { return reset_drawn_; }
  /// The oracle's next action on the current world (pick at the object's current pose,
  /// fingers across its narrower side), or false when the scene has no oracle step left.
  bool oracle_action(Action* action) const;
  /// Observes the current world (with the arm when EnvironmentOptions::observe_with_arm).
  Observation observe() const;
  /// The bundled robot URDF: resource_dir()/robots/j2n6s200/j2n6s200.urdf ($INK_RESOURCE_DIR,
  /// else the installed share/inkstudio, else the source tree's resources/; core/util/resources.h).
  static std::string default_urdf();

 private:
  CircuitPlan draw_circuit(CircuitId c);
  Observation observe(bool with_arm) const;
  EnvironmentOptions options_;
  std::shared_ptr<const RobotModel> robot_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<ArmController> arm_;
  std::unique_ptr<PickPlaceRunner> pick_place_;
  Scene initial_;
  std::uint64_t seed_ = 0;
  int steps_total_ = 0, steps_taken_ = 0;
  std::vector<CircuitPlan> reset_drawn_;
  mutable std::uint64_t observations_ = 0;
};

}  // namespace ink
