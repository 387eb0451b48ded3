// Subcommands whose issues have not landed yet. Each parses its documented arguments (so
// `--help` shows the interface and bad usage is still exit 2) and then says plainly that it
// is not implemented, with exit code 3. Nothing here pretends to work.

#include <memory>

#include "eval/cli/app.h"
#include "nav/core/errors.h"

namespace semnav::cli {
namespace {

struct StubArgs {
  std::string input, output, map, gate = "mode", noise, format, pose, camera, target;
  std::uint64_t seed = 0;
  int frames = 0, jobs = 1;
  double time_s = 0.0;
  bool json = false, resume = false, slurm = false, export_labels = false;
};

void NotImplemented(const std::string& name, const Context& context) {
  (void)context;
  throw InternalError("'" + name + "' is not implemented yet");
}

CLI::App* Stub(CLI::App& parent, const std::string& name, const std::string& path,
               const std::string& help, Context& context) {
  CLI::App* cmd = AddCommand(parent, name, help + " [not implemented yet]");
  cmd->callback([path, &context] { NotImplemented(path, context); });
  return cmd;
}

}  // namespace

void RegisterStubCommands(CLI::App& app, Context& context) {
  StubArgs* a = &context.Hold<StubArgs>();
  const auto gates = CLI::IsMember({"off", "mode", "bayes"});

  CLI::App* scene = AddCommand(app, "scene", "Build and inspect street scenes");
  scene->require_subcommand(1);



  // `map` has the subcommand `info` (map_info_command.cpp): the stub callback runs only when
  // `map` itself was asked for, not after `map info`.
  CLI::App* map = AddCommand(app, "map", "Build a geo-referenced landmark map from a drive [not implemented yet]");
  map->callback([map, &context] {
    if (map->get_subcommands().empty()) NotImplemented("map", context);
  });
  map->add_option("drive", a->input, "Drive folder");
  map->add_option("-o,--output", a->output, "Map file (.sqlite)");
  map->add_option("--gate", a->gate, "off | mode | bayes")->check(gates);
  map->add_option("--noise", a->noise, "Segmentation noise config");
  map->add_option("--seed", a->seed, "Noise seed");

  // `eval` itself is eval_command.cpp (RegisterEvalCommand, called before this).
  CLI::App* eval = app.get_subcommand("eval");
  CLI::App* resection = Stub(*eval, "resection", "eval resection", "Camera resection against a map", context);
  resection->add_option("drive", a->input, "Drive folder")->required();
  resection->add_option("--map", a->map, "Landmark map")->required();
  resection->add_flag("--json", a->json, "Print one JSON object");

  CLI::App* run = Stub(app, "run", "run", "Run a whole experiment and write its report", context);
  run->add_option("config", a->input, "Experiment config")->required();
  run->add_option("-o,--output", a->output, "Output folder")->required();

  CLI::App* sweep = Stub(app, "sweep", "sweep", "Sweep an experiment grid locally or on Slurm", context);
  sweep->add_option("config", a->input, "Sweep config")->required();
  sweep->add_option("-o,--output", a->output, "Output folder")->required();
  sweep->add_option("--jobs", a->jobs, "Local worker processes")->check(CLI::Range(1, 256));
  sweep->add_flag("--slurm", a->slurm, "Submit as a Slurm job array");

}

}  // namespace semnav::cli
