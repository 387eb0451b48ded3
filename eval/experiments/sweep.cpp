#include "eval/experiments/sweep.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "eval/experiments/runner.h"
#include "eval/experiments/slurm.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"

namespace semnav::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kExitFailed = 3;

// `exe --threads T sweep CONFIG -o OUT EXTRA... --set S...` (global options before the
// subcommand, as RunSteps passes them).
std::vector<std::string> SemnavSweepArgv(const fs::path& exe, const SweepRunOptions& run, int threads,
                                         const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {exe.string(), "--threads", std::to_string(threads), "sweep",
                                   fs::absolute(run.config_path).string(), "-o", fs::absolute(run.out_dir).string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  for (const std::string& s : run.set_args) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

int RunOnSlurm(const ExperimentOptions& options, const SweepRunOptions& run) {
  const int points = SweepPointCount(options);
  const fs::path out = fs::absolute(run.out_dir).lexically_normal();
  fs::create_directories(out / "slurm");
  // The tasks run on other hosts (in general): they get the binary's real path.
  fs::path exe = run.steps.executable;
  if (exe.empty()) exe = fs::read_symlink("/proc/self/exe");
  const SlurmEnv env{run.slurm_conf};
  // A task's steps use the CPUs Slurm gave it, not every core of the node (several tasks share
  // a node); like the local --jobs split, the thread count does not change any result.
  const int threads = run.threads > 0 ? run.threads : options.sweep.slurm_cpus_per_task;

  SlurmArrayJob array;
  array.name = "semnav-sweep-" + options.name;
  array.command = SemnavSweepArgv(exe, run, threads, {"--point-from-env", "--quiet"});
  array.array_size = points;
  array.cpus_per_task = options.sweep.slurm_cpus_per_task;
  array.output_pattern = (out / "slurm" / "point_%A_%a.out").string();
  array.working_dir = fs::current_path().string();
  const SlurmJobId array_id = SubmitArray(array, env);

  SlurmArrayJob aggregate;
  aggregate.name = "semnav-sweep-" + options.name + "-report";
  aggregate.command = SemnavSweepArgv(exe, run, threads, {"--quiet"});
  aggregate.output_pattern = (out / "slurm" / "aggregate_%j.out").string();
  aggregate.working_dir = array.working_dir;
  const SlurmJobId aggregate_id = SubmitDependent(array_id, aggregate, env);
  if (!run.quiet) {
    std::cerr << "[sweep] submitted " << points << " points as Slurm array " << array_id.value
              << ", aggregation job " << aggregate_id.value << " (afterok)\n";
  }
  const SlurmWaitSummary wait =
      WaitForJobs({array_id, aggregate_id}, std::chrono::minutes(options.sweep.slurm_timeout_min), env,
                  std::chrono::milliseconds(250), std::chrono::milliseconds(3000));
  const SlurmTaskState* agg = nullptr;
  int array_failed = 0;
  for (const SlurmTaskState& t : wait.tasks) {
    if (t.job == aggregate_id) agg = &t;
    if (t.job == array_id && t.state != "COMPLETED") ++array_failed;
  }
  if (wait.status == SlurmWaitStatus::kTimedOut) {
    std::cerr << "semnav: error: sweep on Slurm timed out after " << options.sweep.slurm_timeout_min
              << " min: " << wait.message << "\n";
    return kExitFailed;
  }
  // Each failed point by name, with the last line of its task's log (the task prints the
  // failing step's error there).
  for (const SlurmTaskState& t : wait.tasks) {
    if (!(t.job == array_id) || t.state == "COMPLETED" || !t.task) continue;
    const fs::path log = out / "slurm" / ("point_" + std::to_string(array_id.value) + "_" + std::to_string(*t.task) + ".out");
    std::string why = LastLineOf(log);
    if (why.empty()) why = "no log " + log.string();
    std::cerr << "semnav: error: sweep point " << *t.task << " (" << SweepPointLabel(options, *t.task) << "): Slurm task "
              << t.state << (t.state == "FAILED" ? " exit " + std::to_string(t.exit_code) : std::string()) << ": " << why
              << "\n";
  }
  if (agg == nullptr || (agg->state != "COMPLETED" && agg->exit_code != 1)) {
    std::cerr << "semnav: error: sweep on Slurm failed (" << array_failed << " of " << points
              << " points failed; logs in " << (out / "slurm").string() << "): " << wait.message << "\n";
    return kExitFailed;
  }
  // The aggregation wrote metrics.json; the gates are checked again here for the table.
  const nlohmann::json metrics =
      nlohmann::json::parse(ReadFileCapped(out / "metrics.json", std::size_t{256} << 20));
  const std::vector<GateResult> gates = EvaluateGates(options, metrics);
  std::cout << FormatGateTable(gates);
  std::cout << "report: " << (out / "report.html").string() << "\n";
  for (const GateResult& g : gates) {
    if (!g.pass) return 1;
  }
  return 0;
}

}  // namespace

int SweepPointCount(const ExperimentOptions& options) {
  const SweepOptions& s = options.sweep;
  if (s.drives.empty() || s.label_error_rates.empty() || s.policies.empty() || s.noise.empty()) {
    throw InputError("sweep: give drives, noise, label_error_rates and policies");
  }
  return static_cast<int>(s.drives.size() * s.label_error_rates.size() * s.policies.size() *
                          options.seeds.size());
}

std::string SweepPointLabel(const ExperimentOptions& options, int index) {
  const int points = SweepPointCount(options);
  if (index < 0 || index >= points) {
    throw InputError("sweep point " + std::to_string(index) + ": the sweep has points 0.." + std::to_string(points - 1));
  }
  const SweepOptions& s = options.sweep;
  auto i = static_cast<std::size_t>(index);
  const std::uint64_t seed = options.seeds[i % options.seeds.size()];
  i /= options.seeds.size();
  const std::string& policy = s.policies[i % s.policies.size()];
  i /= s.policies.size();
  const double rate = s.label_error_rates[i % s.label_error_rates.size()];
  i /= s.label_error_rates.size();
  char rate_text[32];
  std::snprintf(rate_text, sizeof rate_text, "%g", rate);
  return s.drives[i] + " ler " + rate_text + " " + policy + " seed " + std::to_string(seed);
}

int RunSweep(const ExperimentOptions& options, const SweepRunOptions& run) {
  const int points = SweepPointCount(options);
  if (run.slurm) return RunOnSlurm(options, run);
  if (run.point) {
    if (*run.point < 0 || *run.point >= points) {
      throw InputError("--point " + std::to_string(*run.point) + ": the sweep has points 0.." +
                       std::to_string(points - 1));
    }
    const fs::path out = fs::absolute(run.out_dir).lexically_normal();
    const ExperimentPlan plan = BuildExperimentPlan(options, out, PlanMode::kSweep,
                                                    ExecutableKey(StepExecutable(run.steps.executable)));
    RunStepsOptions steps = run.steps;
    steps.subset = {plan.sweep.at(static_cast<std::size_t>(*run.point)).step};
    const RunStepsSummary summary = RunSteps(plan.steps, out, steps);
    if (summary.failed + summary.skipped > 0) {
      for (const StepOutcome& o : summary.outcomes) {
        if (o.status == StepStatus::kFailed) {
          std::cerr << "semnav: error: sweep point " << *run.point << ": step failed: " << o.message << "\n";
        }
      }
      return kExitFailed;
    }
    return 0;
  }
  RunExperimentOptions experiment;
  experiment.out_dir = run.out_dir;
  experiment.config_path = run.config_path;
  experiment.mode = PlanMode::kSweep;
  experiment.steps = run.steps;
  experiment.quiet = run.quiet;
  const ExperimentSummary summary = RunExperiment(options, experiment);
  std::cout << "sweep: " << points << " points; steps: " << summary.steps.ran << " ran, "
            << summary.steps.cached << " cached, " << summary.steps.failed << " failed, "
            << summary.steps.skipped << " skipped\n";
  std::cout << FormatGateTable(summary.gates);
  std::cout << "report: " << (fs::absolute(run.out_dir) / "report.html").string() << "\n";
  // Failed points are an error of the sweep, as on Slurm (where a failed task is exit 3).
  int failed = 0, index = 0;
  for (const nlohmann::json& p : summary.metrics["sweep"]["points"]) {
    if (p.contains("error")) {
      ++failed;
      std::cerr << "semnav: error: sweep point " << index << " (" << SweepPointLabel(options, index)
                << "): " << p["error"].get<std::string>() << "\n";
    }
    ++index;
  }
  return failed > 0 ? kExitFailed : summary.exit_code;
}

}  // namespace semnav::eval
