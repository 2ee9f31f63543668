#pragma once
// inkctl sub-commands. Each returns the process exit code (see `inkctl --help`).

namespace inkctl {

/// Exit codes shared by all sub-commands.
enum Exit : int {
  kOk = 0,
  kFailed = 1,       ///< the command ran but the result is negative (invalid scene, no path...)
  kUsage = 2,        ///< bad command line
  kInputError = 3,   ///< an input file could not be read or parsed
  kDeviceError = 4,  ///< a device refused, faulted or timed out
};

int cmd_validate(int argc, char** argv);
int cmd_generate(int argc, char** argv);
int cmd_plan(int argc, char** argv);
/// inkctl sim: pick-and-place actions in the Bullet simulation, observations as PNG.
int cmd_sim(int argc, char** argv);
/// inkctl demos / train / infer / eval / table: Transporter learning (cmd_learn.cpp).
int cmd_demos(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_infer(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_table(int argc, char** argv);
int cmd_emulate(int argc, char** argv);
int cmd_send(int argc, char** argv);
int cmd_export(int argc, char** argv);
/// inkctl program: a drawing plan from a scene and its actions (core/program/plan_builder.h).
int cmd_program(int argc, char** argv);
/// inkctl approve: record the operator's approval (name, time, hash) in a plan file.
int cmd_approve(int argc, char** argv);

}  // namespace inkctl
