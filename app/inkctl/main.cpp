// inkctl: the headless InkStudio command line. Wiring only; the work is in core/ and hw/.
#include "app/inkctl/cli.h"
#include "app/inkctl/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"InkStudio's headless command line", "inkctl"};
  // One line per sub-command in `inkctl --help`, in this order.
  const std::vector<inkctl::Command> commands = {
      inkctl::add_validate(app), inkctl::add_generate(app), inkctl::add_plan(app),
      inkctl::add_sim(app),      inkctl::add_program(app),  inkctl::add_approve(app),
      inkctl::add_demos(app),    inkctl::add_train(app),    inkctl::add_infer(app),
      inkctl::add_eval(app),     inkctl::add_table(app),    inkctl::add_emulate(app),
      inkctl::add_send(app),     inkctl::add_export(app),
  };
  return inkctl::run_cli(app, commands, argc, argv);
}
