#include "core/sim/environment.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/planning/episode.h"
#include "core/scene/task_generator.h"
#include "core/terrain/terrain.h"
#include "core/util/resources.h"

namespace ink {

std::string Environment::default_urdf() {
  return resource_dir() + "/robots/j2n6s200/j2n6s200.urdf";
}

Environment::Environment(EnvironmentOptions options) : options_(std::move(options)) {
  robot_ = std::make_shared<const RobotModel>(
      RobotModel::load(options_.urdf.empty() ? default_urdf() : options_.urdf));
}

Environment::~Environment() = default;

Observation Environment::reset(const Scene& scene, std::uint64_t seed) {
  pick_place_.reset();
  arm_.reset();
  world_.reset();
  reset_drawn_.clear();
  initial_ = scene;
  seed_ = seed;
  observations_ = 0;
  steps_total_ = scene.episode_steps();
  steps_taken_ = 0;
  observer_ =
      std::make_unique<Observer>(default_rig_cameras(), scene.workspace, options_.depth_noise);
  SimOptions sim = options_.sim;
  sim.contact_fingers = sim.contact_fingers || options_.grasp == GraspMode::Contact;
  world_ = std::make_unique<SimWorld>(scene, robot_, sim);
  arm_ = std::make_unique<ArmController>(*world_);
  arm_->reset_home();
  pick_place_ = std::make_unique<PickPlaceRunner>(*world_, *arm_, options_.pick_place);
  world_->step(60);  // let objects settle on their supports
  // Inverted electrodes: circuit A is drawn one step before the last action, so the last
  // action is chosen from an observation that shows its ink (a one-step episode: now).
  if (initial_.electrodes.inverted && steps_total_ == 1) reset_drawn_.push_back(draw_circuit(CircuitId::A));
  return observe();
}

Observation Environment::reset(const std::string& task, std::uint64_t seed) {
  const PlannerKind planner = options_.planner;
  const EpisodeScorer scorer = [planner](const Scene& s, const std::vector<OracleAction>& a) {
    return run_episode(s, a, planner).total_reward;
  };
  return reset(generate_task(task, seed, scorer).scene, seed);
}

Observation Environment::observe() const {
  return observe(options_.observe_with_arm);
}

Observation Environment::observe(bool with_arm) const {
  return observer_->observe(*world_, seed_ * 1000003 + observations_++, with_arm);
}

bool Environment::oracle_action(Action* action) const {
  const auto& oracle = initial_.task.oracle;
  if (steps_taken_ >= static_cast<int>(oracle.size())) return false;
  const OracleAction& oa = oracle[steps_taken_];
  const Scene now = world_->to_scene();
  const int i = now.find_object(oa.object);
  if (i < 0) return false;
  // Fingers close across the object's narrower horizontal extent; the place yaw turns with
  // the pick yaw so the object still lands at the oracle's yaw.
  const Object& o = now.objects[i];
  action->pick = oracle_pick(o);
  const double turn = action->pick.yaw - o.pose.yaw;
  action->place = {oa.place.x, oa.place.y, oa.place.yaw + turn};
  return true;
}

CircuitPlan Environment::draw_circuit(CircuitId c) {
  const Scene now = world_->to_scene();
  const Terrain t = build_terrain(now);
  CircuitPlan plan = plan_circuit(now, t, c, options_.planner);
  if (plan.feasible && !plan.drawn) world_->add_stroke(plan_stroke(plan, now));
  return plan;
}

StepResult Environment::step(const Action& a) {
  if (!world_) throw std::logic_error("Environment::step before reset");
  if (steps_taken_ >= steps_total_)
    throw std::logic_error("Environment::step after the episode ended");
  StepResult r;
  r.info.step = steps_taken_;
  const bool last = steps_taken_ + 1 == steps_total_;
  if (options_.observe_with_arm)
    pick_place_->set_on_grasp([this, &r] { r.info.grasp_observation = observe(true); });
  // The primitives decide on observations without the arm, whatever the pictures show.
  r.info.pick = pick_place_->pick(observe(false).heightmap, a.pick.x, a.pick.y, a.pick.yaw);
  pick_place_->set_on_grasp({});
  if (r.info.pick == PrimitiveStatus::Ok) {
    r.info.place = pick_place_->place(observe(false).heightmap, a.place.x, a.place.y, a.place.yaw);
  } else {
    r.info.place = PrimitiveStatus::NothingGrasped;
  }
  world_->detach();
  pick_place_->go_home();
  arm_->wait(0.2);
  ++steps_taken_;
  // Inverted electrodes: circuit A right after the second-to-last action, before the
  // observation the last action is chosen from.
  if (initial_.electrodes.inverted && steps_taken_ + 1 == steps_total_)
    r.info.drawn.push_back(draw_circuit(CircuitId::A));
  if (last) {
    // Both circuits after all actions (A only if not drawn already), then the paper reward.
    if (!initial_.electrodes.inverted) r.info.drawn.push_back(draw_circuit(CircuitId::A));
    r.info.drawn.push_back(draw_circuit(CircuitId::B));
    const ScenePlan final_plan = plan_scene(world_->to_scene(), options_.planner);
    r.info.total_reward = final_plan.total_reward;
    r.reward = final_plan.total_reward;
    r.done = true;
  }
  r.observation = observe();
  return r;
}

}  // namespace ink
