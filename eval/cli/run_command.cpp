// `semnav run CONFIG -o OUT [--jobs N]`: a whole experiment (configs/experiments/*.yaml) as
// cached steps, its metrics, report and accuracy gates (eval/experiments/runner.h,
// docs/experiments.md). --set overrides apply to the experiment file (e.g.
// `--set gates.odometry_gated_drift_pct.max=0.5`). Prints a step summary and the gate table
// on stdout; exit 0 when every gate passes, 1 when one fails or its metric is missing, 2 for a
// bad experiment file. Failed steps do not stop the run: their tables say why.

#include <iostream>

#include "eval/cli/app.h"
#include "eval/experiments/runner.h"
#include "nav/core/errors.h"

namespace semnav::cli {
namespace {

struct RunArgs {
  std::string config, output;
  int jobs = 1;
};

}  // namespace

void RegisterRunCommand(CLI::App& app, Context& context) {
  RunArgs& a = context.Hold<RunArgs>();
  CLI::App* run = AddCommand(app, "run", "Run a whole experiment and write its report");
  run->add_option("config", a.config, "Experiment config (configs/experiments/*.yaml)")->required();
  run->add_option("-o,--output", a.output, "Output folder (steps are cached in OUT/steps)")->required();
  run->add_option("--jobs", a.jobs, "Steps run at once")->check(CLI::Range(1, 256));
  run->callback([&a, &context] {
    const eval::ExperimentOptions options = eval::LoadExperiment(a.config, context.Overrides());
    eval::RunExperimentOptions r;
    r.out_dir = a.output;
    r.config_path = a.config;
    r.steps.jobs = a.jobs;
    r.steps.common_args = eval::ChildArgs(context.global.threads, a.jobs);
    r.steps.verbose = !context.global.quiet;
    r.quiet = context.global.quiet;
    const eval::ExperimentSummary s = eval::RunExperiment(options, r);
    std::cout << "run " << options.name << ": steps " << s.steps.ran << " ran, " << s.steps.cached
              << " cached, " << s.steps.failed << " failed, " << s.steps.skipped << " skipped ("
              << s.steps.spawned << " processes)\n";
    std::cout << eval::FormatGateTable(s.gates);
    std::cout << "report: " << (std::filesystem::absolute(a.output) / "report.html").string() << "\n";
    context.exit_code = s.exit_code;
  });
}

}  // namespace semnav::cli
