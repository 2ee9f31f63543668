#pragma once
// The numbers a person sets for demonstrations, training and evaluation, declared once: key
// (inkctl's option without "--"), label, range, default and a one-line help. The Training
// dock's fields and inkctl's checks and help texts are built from this table.

#include <string>
#include <vector>

namespace ink {

struct TrainingParameter {
  const char* key;    ///< "demos", "iters", "learning-rate", "seed", "episodes", ...
  const char* label;  ///< for a person
  double min, max;
  double default_value;
  bool whole;        ///< an integer
  const char* help;  ///< one line
};

/// demos, iters, learning-rate, seed, episodes, checkpoint-every.
const std::vector<TrainingParameter>& training_parameters();
/// The entry named `key`; throws std::out_of_range for another name.
const TrainingParameter& training_parameter(const std::string& key);

}  // namespace ink
