#pragma once
// inkctl sub-commands. Each add_ function adds its sub-command and options to the one CLI11 app
// (cli.h) and returns what runs it; that returns the process exit code (see `inkctl --help`).

#include "app/inkctl/cli.h"

namespace inkctl {

/// Exit codes shared by all sub-commands.
enum Exit : int {
  kOk = 0,
  kFailed = 1,       ///< the command ran but the result is negative (invalid scene, no path...)
  kUsage = 2,        ///< bad command line
  kInputError = 3,   ///< an input file could not be read or parsed
  kDeviceError = 4,  ///< a device refused, faulted or timed out
};

/// inkctl validate / generate / plan: scene -> terrain -> ink path -> reward (cmd_scene.cpp).
Command add_validate(CLI::App& app);
Command add_generate(CLI::App& app);
Command add_plan(CLI::App& app);
/// inkctl sim: pick-and-place actions in the Bullet simulation, observations as PNG.
Command add_sim(CLI::App& app);
/// inkctl program: a drawing plan from a scene and its actions (core/program/plan_builder.h).
Command add_program(CLI::App& app);
/// inkctl approve: record the operator's approval (name, time, hash) in a plan file.
Command add_approve(CLI::App& app);
/// inkctl demos / train / infer / eval / table: Transporter learning (cmd_learn.cpp).
Command add_demos(CLI::App& app);
Command add_train(CLI::App& app);
Command add_infer(CLI::App& app);
Command add_eval(CLI::App& app);
Command add_table(CLI::App& app);
/// inkctl emulate / send / export: GRBL devices, streaming and G-code files (cmd_hw.cpp).
Command add_emulate(CLI::App& app);
Command add_send(CLI::App& app);
Command add_export(CLI::App& app);

}  // namespace inkctl
