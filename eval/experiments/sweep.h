#pragma once
// `semnav sweep`: the label-error-rate x gate-policy x seed x drive grid of an experiment's
// `sweep:` section (docs/experiments.md "Sweeps"), through the same step cache as `run`.
//  - locally: all points' steps with up to --jobs at once, then metrics, curves and report;
//  - one point (`--point I`, or `--point-from-env` reading SLURM_ARRAY_TASK_ID): only that
//    point's steps (and its drive), no report; exit 3 when a step failed;
//  - on Slurm (`--slurm`): a job array with one task per point (each runs
//    `semnav sweep CONFIG -o OUT --point-from-env`) and an afterok aggregation job that runs
//    `semnav sweep CONFIG -o OUT` (every step cached by then, so it only aggregates);
//    the submitter waits (eval/experiments/slurm.h) and prints the gate table. Shared steps
//    (a drive used by many points) run once: step folders are flock'ed.
// The metrics are the same either way: they come from the same step folders.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eval/experiments/experiment_config.h"
#include "eval/experiments/step_cache.h"

namespace semnav::eval {

/// How to run a sweep.
struct SweepRunOptions {
  std::filesystem::path config_path;   // the experiment file (passed on to Slurm tasks)
  std::filesystem::path out_dir;
  RunStepsOptions steps;               // jobs, executable, child args
  bool slurm = false;
  std::optional<int> point;            // run only this point (0-based)
  std::vector<std::string> set_args;   // the --set list, forwarded to Slurm tasks verbatim
  std::string slurm_conf;              // SLURM_CONF for the Slurm commands; "" = inherited
  int threads = 0;                     // --threads of every Slurm task's steps; 0 = the
                                       // sweep's slurm_cpus_per_task
  bool quiet = false;
};

/// Number of points of the grid (drives x rates x policies x seeds). InputError when the
/// experiment has no usable sweep section.
int SweepPointCount(const ExperimentOptions& options);

/// "ci_spring_morning ler 0.2 mode seed 1": the grid point `index` (drive x rate x policy x
/// seed, in that order, as the plan and the Slurm array number them). InputError when out of
/// range.
std::string SweepPointLabel(const ExperimentOptions& options, int index);

/// Runs the sweep as described above and returns the exit code: 0 ok (all gates pass), 1 a
/// gate failed or is missing, 3 a point or Slurm job failed (each failed point is named on
/// stderr with its error; a whole local sweep still writes its report first).
/// InputError for bad configs, an out-of-range point, or Slurm not reachable.
int RunSweep(const ExperimentOptions& options, const SweepRunOptions& run);

}  // namespace semnav::eval
