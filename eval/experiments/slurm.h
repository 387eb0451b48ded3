#pragma once
// Submitting and watching Slurm job arrays for `semnav sweep --slurm` (ARCHITECTURE.md
// section 1 item 6; NOTES.md "Sweeps on a cluster").
//
// The sweep submits one array job (one task per sweep cell, task i reads SLURM_ARRAY_TASK_ID)
// and one aggregation job with `--dependency=afterok:<array id>`, then polls the controller.
// Accounting may be off (the local test cluster of scripts/slurm/local-cluster has no
// slurmdbd), so states come from `scontrol -o show job`, not `sacct`; a job is only visible
// there for the controller's MinJobAge after it ends.
//
// Every Slurm command runs through posix_spawn with its arguments as an argv vector (never a
// shell string); a missing command or an unreachable controller is an InputError with a
// one-line message.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace semnav::eval {

/// A Slurm job id as printed by `sbatch --parsable` (the array's master id for arrays).
struct SlurmJobId {
  std::int64_t value = 0;
  friend bool operator==(SlurmJobId a, SlurmJobId b) { return a.value == b.value; }
};

/// One batch submission: a job array of `array_size` tasks 0..array_size-1, or a single job
/// when array_size == 0. Exactly one of `script` and `command` is set.
struct SlurmArrayJob {
  std::string name;                      // --job-name; non-empty, no whitespace
  std::string script;                    // batch script file run by every task, or ""
  std::vector<std::string> script_args;  // arguments after the script
  std::vector<std::string> command;      // argv run by every task (quoted into --wrap), or {}
  int array_size = 0;                    // number of array tasks; 0 = not an array
  int max_parallel = 0;                  // at most this many tasks at once (`%N`); 0 = no cap
  int cpus_per_task = 1;                 // --cpus-per-task, >= 1
  int memory_mb = 0;                     // --mem in MiB per node; 0 = partition default
  int time_limit_min = 0;                // --time in minutes; 0 = partition default
  std::string output_pattern;            // --output, e.g. "logs/%A_%a.out" (the folder must
                                         // exist: a task that cannot open it FAILs); "" = default
  std::string working_dir;               // --chdir; "" = the submitter's current folder
  std::string partition;                 // --partition; "" = the default partition
};

/// Where the Slurm commands find their cluster: `conf` is passed to them as SLURM_CONF (empty:
/// they inherit this process's environment, i.e. the system's /etc/slurm/slurm.conf).
struct SlurmEnv {
  std::string conf;
};

/// The state of one array task (or of a non-array job) as `scontrol` reports it.
struct SlurmTaskState {
  SlurmJobId job;            // the array's master id (the id that was submitted)
  std::optional<int> task;   // SLURM_ARRAY_TASK_ID; empty for a non-array job
  std::string state;         // JobState: PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, ...
  std::string reason;        // Reason, e.g. "Dependency", "DependencyNeverSatisfied", "None"
  int exit_code = 0;         // the batch script's exit status (first half of ExitCode=a:b)
  bool terminal = false;     // the state cannot change any more
};

/// How WaitForJobs ended. Expected outcomes, not errors.
enum class SlurmWaitStatus {
  kCompleted,  // every task of every job is COMPLETED
  kFailed,     // every task is terminal and at least one is not COMPLETED
  kTimedOut,   // the timeout passed with tasks still pending or running
};

/// The result of WaitForJobs: status, a one-line message, and the last states seen.
struct SlurmWaitSummary {
  SlurmWaitStatus status = SlurmWaitStatus::kTimedOut;
  std::string message;
  std::vector<SlurmTaskState> tasks;    // all tasks of all jobs waited for, in job order
  std::vector<SlurmJobId> cancelled;    // jobs cancelled for DependencyNeverSatisfied
  double seconds = 0.0;                 // wall time spent waiting
};

/// The argv of `sbatch` for `job` (argv[0] = "sbatch"), with `--parsable`, `--array=0-N[%M]`,
/// `--dependency=afterok:ID` when `after_ok` is set, and the script or `--wrap` last. Pure;
/// throws InputError naming the field when the job is invalid (empty or spaced name, both or
/// neither of script/command, negative sizes, cpus_per_task < 1).
std::vector<std::string> SbatchArgv(const SlurmArrayJob& job,
                                    std::optional<SlurmJobId> after_ok = std::nullopt);

/// Quotes `arg` for a POSIX shell (single quotes; ' becomes '\''), so a --wrap string runs
/// exactly the given argv.
std::string ShellQuote(const std::string& arg);

/// Parses `sbatch --parsable` output ("123" or "123;cluster"); InputError when it is not one.
SlurmJobId ParseSbatchJobId(const std::string& out);

/// Parses `scontrol -o show job ID` output (one line per task; pending tasks may be grouped
/// as "ArrayTaskId=2-3,5%2", which is expanded to one entry per task). InputError on a line
/// without JobId or JobState.
std::vector<SlurmTaskState> ParseScontrolJobs(const std::string& out);

/// True for the Slurm job states that cannot change any more (COMPLETED, FAILED, CANCELLED,
/// TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, BOOT_FAIL, DEADLINE, PREEMPTED).
bool IsTerminalJobState(const std::string& state);

/// Submits `job` as an array with `sbatch`; returns its id. InputError when sbatch is not
/// installed, the controller is unreachable or sbatch rejects the job (its message included).
SlurmJobId SubmitArray(const SlurmArrayJob& job, const SlurmEnv& env);

/// Submits `job` to start only after every task of `after_ok_of` has COMPLETED
/// (`--dependency=afterok:ID`). If one fails, Slurm keeps it pending with reason
/// DependencyNeverSatisfied; WaitForJobs cancels it then. Errors as SubmitArray.
SlurmJobId SubmitDependent(SlurmJobId after_ok_of, const SlurmArrayJob& job, const SlurmEnv& env);

/// The per-task states of job `id` from `scontrol -o show job`. InputError when scontrol is
/// missing, the controller is unreachable, or the job is unknown (never submitted, or purged
/// after the controller's MinJobAge).
std::vector<SlurmTaskState> JobStates(SlurmJobId id, const SlurmEnv& env);

/// Polls JobStates of `ids` until every task is terminal or `timeout` passes: every `poll`
/// after a state changed, backing off by 1.5x per unchanged poll up to `max_poll` (default:
/// `poll`, i.e. a fixed interval). A job pending with reason DependencyNeverSatisfied is
/// cancelled with `scancel` (it would never run) and reported CANCELLED and in `cancelled`.
/// Errors as JobStates.
SlurmWaitSummary WaitForJobs(const std::vector<SlurmJobId>& ids, std::chrono::milliseconds timeout,
                             const SlurmEnv& env,
                             std::chrono::milliseconds poll = std::chrono::milliseconds(250),
                             std::chrono::milliseconds max_poll = std::chrono::milliseconds(0));

}  // namespace semnav::eval
