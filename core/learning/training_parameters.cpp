#include "core/learning/training_parameters.h"

#include <stdexcept>

namespace ink {

const std::vector<TrainingParameter>& training_parameters() {
  static const std::vector<TrainingParameter> list = {
      {"demos", "demonstrations", 1, 100000, 100, true,
       "demonstrations to generate, and to train on (the first N of the task)"},
      {"iters", "iterations", 1, 10000000, 1000, true,
       "training iterations of a new run (batch 1; the paper: 1000)"},
      {"learning-rate", "learning rate", 1e-6, 1.0, 1e-4, false,
       "Adam learning rate of both modules (the paper: 0.0001)"},
      {"seed", "seed", 0, 1 << 30, 0, true,
       "base seed: demonstration seeds 2 (S + i), test seeds 2 (S + i) + 1, weight "
       "initialisation and sampling"},
      {"episodes", "test episodes", 1, 10000, 50, true,
       "test episodes of an evaluation (unseen seeds)"},
      {"checkpoint-every", "checkpoint every", 0, 10000000, 100, true,
       "iterations between checkpoints (0: only at the end)"},
  };
  return list;
}

const TrainingParameter& training_parameter(const std::string& key) {
  for (const TrainingParameter& p : training_parameters())
    if (key == p.key) return p;
  throw std::out_of_range("no training parameter " + key);
}

}  // namespace ink
