#include "core/program/drawing_plan.h"

#include "core/program/scene_replay.h"

namespace ink {

Scene scene_before_step(const DrawingPlan& plan, std::size_t step) {
  SceneReplay s(plan.scene);
  for (std::size_t i = 0; i < step && i < plan.steps.size(); ++i) s.apply(plan.steps[i]);
  return s.scene();
}

}  // namespace ink
