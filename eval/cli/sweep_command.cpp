// `semnav sweep CONFIG -o OUT [--jobs N | --slurm] [--point I | --point-from-env]`: the
// experiment's sweep grid (label-error rate x gate policy x seed x drive) through the step
// cache of `semnav run`, locally or as a Slurm job array with an afterok aggregation job
// (eval/experiments/sweep.h, docs/experiments.md "Sweeps"). Exit codes as `run`, and 3 when a
// sweep point or a Slurm job failed.

#include <cstdlib>
#include <iostream>

#include "eval/cli/app.h"
#include "eval/experiments/experiment_config.h"
#include "eval/experiments/sweep.h"
#include "nav/core/errors.h"

namespace semnav::cli {

namespace {

struct SweepArgs {
  std::string config, output;
  int jobs = 1;
  int point = -1;
  bool slurm = false, point_from_env = false;
};

}  // namespace

void RegisterSweepCommand(CLI::App& app, Context& context) {
  SweepArgs& a = context.Hold<SweepArgs>();
  CLI::App* sweep = AddCommand(app, "sweep", "Sweep an experiment grid locally or on Slurm");
  sweep->add_option("config", a.config, "Experiment config with a sweep: section")->required();
  sweep->add_option("-o,--output", a.output, "Output folder")->required();
  CLI::Option* jobs = sweep->add_option("--jobs", a.jobs, "Local steps run at once")->check(CLI::Range(1, 256));
  sweep->add_flag("--slurm", a.slurm, "Submit as a Slurm job array (+ afterok aggregation) and wait")
      ->excludes(jobs);
  CLI::Option* point = sweep->add_option("--point", a.point, "Run only this grid point (0-based)")
                           ->check(CLI::NonNegativeNumber);
  sweep->add_flag("--point-from-env", a.point_from_env, "Run only the point SLURM_ARRAY_TASK_ID")->excludes(point);
  sweep->callback([&a, &context] {
    const eval::ExperimentOptions options = eval::LoadExperiment(a.config, context.Overrides());
    eval::SweepRunOptions r;
    r.config_path = a.config;
    r.out_dir = a.output;
    r.slurm = a.slurm;
    r.set_args = context.global.set;
    r.threads = context.global.threads;
    r.steps.jobs = a.jobs;
    r.steps.common_args = eval::ChildArgs(context.global.threads, a.jobs);
    r.steps.verbose = !context.global.quiet;
    r.quiet = context.global.quiet;
    if (a.point >= 0) r.point = a.point;
    if (a.point_from_env) {
      const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
      if (id == nullptr) throw InputError("--point-from-env: SLURM_ARRAY_TASK_ID is not set");
      try {
        r.point = std::stoi(id);
      } catch (const std::exception&) {
        throw InputError(std::string("--point-from-env: SLURM_ARRAY_TASK_ID='") + id + "' is not a number");
      }
    }
    if (r.slurm && r.point) throw InputError("--slurm: not with --point");
    context.exit_code = eval::RunSweep(options, r);
  });
}

}  // namespace semnav::cli
