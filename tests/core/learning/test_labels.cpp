// What the policy is asked to output is enough to succeed: for every paper task, an oracle
// demonstration replayed through its own training labels (pick pixel, grasp yaw from the
// heightmap, canonical rotation bin, place pixel) in the Environment reaches the
// demonstration threshold, at the paper's image size and at the quick profile's.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/learning/demo_dataset.h"
#include "core/learning/trainer.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

namespace ink {
namespace {

/// Replays `demo` through its labels on `downsample`-times coarser learning images; returns
/// the episode's final reward.
double replay_labels(Environment& env, const DemoEpisode& demo, int downsample) {
  Observation obs = env.reset(demo.task, demo.seed);
  double reward = 0;
  for (const DemoStep& st : demo.steps) {
    const LearnImage im = make_learn_image(obs.heightmap, downsample);
    const PlaceLabel l = demo_label(st, im, 8, true);
    const Action a = pixel_action(obs.heightmap, im, l.pick, l.place, l.bin, 8);
    const StepResult r = env.step(a);
    if (r.done) reward = r.reward;
    obs = r.observation;
  }
  return reward;
}

TEST(Labels, EveryTasksDemonstrationReplaysThroughItsLabels) {
  Environment env;
  for (const std::string& task : paper_task_names()) {
    int checked = 0;
    for (int i = 0; i < 8 && checked < 2; ++i) {
      DemoEpisode demo;
      try {
        demo = record_oracle_episode(env, task, train_seed(0, i));
      } catch (const Error&) {
        continue;  // no layout for this seed
      }
      if (demo.reward < 0.9) continue;  // not a demonstration (reward filter)
      ++checked;
      for (int downsample : {1, 2}) {
        const double r = replay_labels(env, demo, downsample);
        std::printf("%s seed %llu, %dx: oracle %.3f, labels %.3f\n", task.c_str(),
                    static_cast<unsigned long long>(demo.seed), downsample, demo.reward, r);
        EXPECT_GE(r, 0.9) << task << " seed " << demo.seed << " downsample " << downsample;
      }
    }
    EXPECT_EQ(checked, 2) << task;
  }
}

}  // namespace
}  // namespace ink
