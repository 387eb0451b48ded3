#include "eval/experiments/slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <thread>

#include "nav/core/errors.h"

extern char** environ;

namespace semnav::eval {
namespace {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Closes a pipe end once; the spawn path has several early exits.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Close(); }
  int get() const { return fd_; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

// Runs argv[0] from PATH with SLURM_CONF set from `env`, stdin closed, and both output
// streams captured. Throws InputError when the program cannot be started.
CommandResult RunSlurmCommand(const std::vector<std::string>& argv, const SlurmEnv& env) {
  SEMNAV_CHECK(!argv.empty());
  std::vector<std::string> env_strings;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (!env.conf.empty() && std::strncmp(*e, "SLURM_CONF=", 11) == 0) continue;
    env_strings.emplace_back(*e);
  }
  if (!env.conf.empty()) env_strings.push_back("SLURM_CONF=" + env.conf);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = argv;
  std::vector<char*> c_argv;
  for (auto& a : args) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);

  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) throw InputError("cannot create a pipe for " + argv[0]);
  Fd out_r(out_pipe[0]), out_w(out_pipe[1]);
  if (::pipe(err_pipe) != 0) throw InputError("cannot create a pipe for " + argv[0]);
  Fd err_r(err_pipe[0]), err_w(err_pipe[1]);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_w.get(), 1);
  posix_spawn_file_actions_adddup2(&actions, err_w.get(), 2);
  posix_spawn_file_actions_addclose(&actions, out_r.get());
  posix_spawn_file_actions_addclose(&actions, err_r.get());
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, c_argv[0], &actions, nullptr, c_argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    if (rc == ENOENT) {
      throw InputError("'" + argv[0] +
                       "' not found on PATH: install the Debian package slurm-client "
                       "(scripts/setup installs slurm-wlm)");
    }
    throw InputError("cannot run '" + argv[0] + "': " + std::strerror(rc));
  }
  out_w.Close();
  err_w.Close();

  CommandResult result;
  pollfd fds[2] = {{out_r.get(), POLLIN, 0}, {err_r.get(), POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_count = 2;
  char buffer[4096];
  while (open_count > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof(buffer));
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        fds[i].fd = -1;  // ignored by poll from now on
        --open_count;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// InputError with the command's first stderr line, e.g. "Unable to contact slurm controller".
[[noreturn]] void ThrowCommandFailed(const std::string& what, const CommandResult& r,
                                     const SlurmEnv& env) {
  std::string detail = FirstLine(r.err.empty() ? r.out : r.err);
  if (detail.empty()) detail = "no output";
  throw InputError(what + " failed (exit " + std::to_string(r.exit_code) + "): " + detail +
                   (env.conf.empty() ? "" : " [SLURM_CONF=" + env.conf + "]"));
}

std::string Field(const std::string& line, const std::string& key) {
  // Fields are space-separated "Key=Value"; values of the keys read here contain no spaces.
  const std::string needle = key + "=";
  std::size_t pos = 0;
  while ((pos = line.find(needle, pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') {
      const std::size_t start = pos + needle.size();
      return line.substr(start, line.find(' ', start) - start);
    }
    pos += needle.size();
  }
  return {};
}

int ParseInt(const std::string& text, const std::string& context) {
  try {
    std::size_t used = 0;
    const long value = std::stol(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return static_cast<int>(value);
  } catch (const std::exception&) {
    throw InputError("scontrol: bad number '" + text + "' in " + context);
  }
}

// "2-3,5%2" -> {2, 3, 5}; "7" -> {7}.
std::vector<int> ExpandTaskIds(std::string text, const std::string& line) {
  text = text.substr(0, text.find('%'));
  std::vector<int> ids;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      ids.push_back(ParseInt(part, line));
      continue;
    }
    const int first = ParseInt(part.substr(0, dash), line);
    const int last = ParseInt(part.substr(dash + 1), line);
    if (last < first || last - first > 1000000) {
      throw InputError("scontrol: bad ArrayTaskId range '" + part + "'");
    }
    for (int i = first; i <= last; ++i) ids.push_back(i);
  }
  return ids;
}

void ValidateName(const std::string& name) {
  if (name.empty()) throw InputError("slurm job: name is empty");
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      throw InputError("slurm job '" + name + "': name contains whitespace");
    }
  }
}

}  // namespace

std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::vector<std::string> SbatchArgv(const SlurmArrayJob& job, std::optional<SlurmJobId> after_ok) {
  ValidateName(job.name);
  const std::string where = "slurm job '" + job.name + "': ";
  if (job.script.empty() == job.command.empty()) {
    throw InputError(where + "set exactly one of script and command");
  }
  if (!job.script_args.empty() && job.script.empty()) {
    throw InputError(where + "script_args given without a script");
  }
  if (job.array_size < 0) {
    throw InputError(where + "array_size " + std::to_string(job.array_size) + " < 0");
  }
  if (job.max_parallel < 0) {
    throw InputError(where + "max_parallel " + std::to_string(job.max_parallel) + " < 0");
  }
  if (job.cpus_per_task < 1) {
    throw InputError(where + "cpus_per_task " + std::to_string(job.cpus_per_task) + " < 1");
  }
  if (job.memory_mb < 0) {
    throw InputError(where + "memory_mb " + std::to_string(job.memory_mb) + " < 0");
  }
  if (job.time_limit_min < 0) {
    throw InputError(where + "time_limit_min " + std::to_string(job.time_limit_min) + " < 0");
  }
  if (after_ok && after_ok->value <= 0) {
    throw InputError(where + "dependency on invalid job id " + std::to_string(after_ok->value));
  }

  std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=" + job.name};
  if (job.array_size > 0) {
    std::string array = "--array=0-" + std::to_string(job.array_size - 1);
    if (job.max_parallel > 0) array += "%" + std::to_string(job.max_parallel);
    argv.push_back(array);
  }
  if (after_ok) argv.push_back("--dependency=afterok:" + std::to_string(after_ok->value));
  argv.push_back("--cpus-per-task=" + std::to_string(job.cpus_per_task));
  if (job.memory_mb > 0) argv.push_back("--mem=" + std::to_string(job.memory_mb));
  if (job.time_limit_min > 0) argv.push_back("--time=" + std::to_string(job.time_limit_min));
  if (!job.output_pattern.empty()) argv.push_back("--output=" + job.output_pattern);
  if (!job.working_dir.empty()) argv.push_back("--chdir=" + job.working_dir);
  if (!job.partition.empty()) argv.push_back("--partition=" + job.partition);
  if (!job.script.empty()) {
    argv.push_back(job.script);
    argv.insert(argv.end(), job.script_args.begin(), job.script_args.end());
  } else {
    std::string wrap = "exec";
    for (const auto& arg : job.command) wrap += " " + ShellQuote(arg);
    argv.push_back("--wrap=" + wrap);
  }
  return argv;
}

SlurmJobId ParseSbatchJobId(const std::string& out) {
  const std::string line = FirstLine(out);
  const std::string id_text = line.substr(0, line.find(';'));
  if (id_text.empty() || id_text.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("sbatch --parsable printed '" + line + "', not a job id");
  }
  return SlurmJobId{std::stoll(id_text)};
}

bool IsTerminalJobState(const std::string& state) {
  static const char* const kTerminal[] = {"COMPLETED", "FAILED",        "CANCELLED",
                                          "TIMEOUT",   "OUT_OF_MEMORY", "NODE_FAIL",
                                          "BOOT_FAIL", "DEADLINE",      "PREEMPTED"};
  for (const char* t : kTerminal) {
    if (state == t) return true;
  }
  return false;
}

std::vector<SlurmTaskState> ParseScontrolJobs(const std::string& out) {
  std::vector<SlurmTaskState> tasks;
  std::stringstream ss(out);
  std::string line;
  while (std::getline(ss, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string job_id = Field(line, "JobId");
    std::string state = Field(line, "JobState");
    if (job_id.empty() || state.empty()) {
      throw InputError("scontrol: line without JobId or JobState: '" + line.substr(0, 120) + "'");
    }
    const std::string array_id = Field(line, "ArrayJobId");
    SlurmTaskState base;
    base.job = SlurmJobId{ParseInt(array_id.empty() ? job_id : array_id, "JobId")};
    base.state = state;
    base.reason = Field(line, "Reason");
    const std::string exit_code = Field(line, "ExitCode");
    base.exit_code = exit_code.empty() ? 0 : ParseInt(exit_code.substr(0, exit_code.find(':')),
                                                      "ExitCode of job " + job_id);
    base.terminal = IsTerminalJobState(state);
    const std::string task_ids = Field(line, "ArrayTaskId");
    if (task_ids.empty()) {
      tasks.push_back(base);
      continue;
    }
    for (int task : ExpandTaskIds(task_ids, "ArrayTaskId of job " + job_id)) {
      SlurmTaskState t = base;
      t.task = task;
      tasks.push_back(t);
    }
  }
  return tasks;
}

SlurmJobId SubmitArray(const SlurmArrayJob& job, const SlurmEnv& env) {
  const CommandResult r = RunSlurmCommand(SbatchArgv(job), env);
  if (r.exit_code != 0) ThrowCommandFailed("sbatch of '" + job.name + "'", r, env);
  return ParseSbatchJobId(r.out);
}

SlurmJobId SubmitDependent(SlurmJobId after_ok_of, const SlurmArrayJob& job, const SlurmEnv& env) {
  const CommandResult r = RunSlurmCommand(SbatchArgv(job, after_ok_of), env);
  if (r.exit_code != 0) ThrowCommandFailed("sbatch of '" + job.name + "'", r, env);
  return ParseSbatchJobId(r.out);
}

std::vector<SlurmTaskState> JobStates(SlurmJobId id, const SlurmEnv& env) {
  const std::string id_text = std::to_string(id.value);
  const CommandResult r = RunSlurmCommand({"scontrol", "-o", "show", "job", id_text}, env);
  if (r.exit_code != 0) ThrowCommandFailed("scontrol show job " + id_text, r, env);
  std::vector<SlurmTaskState> tasks = ParseScontrolJobs(r.out);
  if (tasks.empty()) throw InputError("scontrol show job " + id_text + ": no such job");
  // Tasks in ascending order, independent of the controller's listing order.
  std::stable_sort(tasks.begin(), tasks.end(), [](const auto& a, const auto& b) {
    return a.task.value_or(-1) < b.task.value_or(-1);
  });
  return tasks;
}

SlurmWaitSummary WaitForJobs(const std::vector<SlurmJobId>& ids, std::chrono::milliseconds timeout,
                             const SlurmEnv& env, std::chrono::milliseconds poll,
                             std::chrono::milliseconds max_poll) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto deadline = start + timeout;
  max_poll = std::max(max_poll, poll);
  std::chrono::milliseconds interval = poll;
  SlurmWaitSummary summary;
  std::vector<std::string> last_states;
  while (true) {
    summary.tasks.clear();
    bool all_terminal = true;
    for (const SlurmJobId id : ids) {
      for (SlurmTaskState& t : JobStates(id, env)) {
        if (!t.terminal && t.reason == "DependencyNeverSatisfied") {
          const std::string id_text = std::to_string(id.value);
          const CommandResult r = RunSlurmCommand({"scancel", id_text}, env);
          if (r.exit_code != 0) ThrowCommandFailed("scancel " + id_text, r, env);
          if (std::find(summary.cancelled.begin(), summary.cancelled.end(), id) ==
              summary.cancelled.end()) {
            summary.cancelled.push_back(id);
          }
          t.state = "CANCELLED";
          t.terminal = true;
        }
        all_terminal = all_terminal && t.terminal;
        summary.tasks.push_back(t);
      }
    }
    const auto now = Clock::now();
    summary.seconds = std::chrono::duration<double>(now - start).count();
    if (all_terminal) break;
    // Back off while nothing changes (every poll is two scontrol processes, which a long sweep
    // on a small node would otherwise pay thousands of times); poll quickly again after a change.
    std::vector<std::string> states;
    for (const auto& t : summary.tasks) states.push_back(t.state);
    interval = states == last_states ? std::min(max_poll, interval * 3 / 2) : poll;
    last_states = std::move(states);
    if (now >= deadline) {
      summary.status = SlurmWaitStatus::kTimedOut;
      summary.message = "timed out after " + std::to_string(summary.seconds) +
                        " s with tasks still pending or running";
      return summary;
    }
    std::this_thread::sleep_for(std::min<Clock::duration>(interval, deadline - now));
  }
  int failed = 0;
  std::string first_failure;
  for (const auto& t : summary.tasks) {
    if (t.state == "COMPLETED") continue;
    if (failed++ == 0) {
      first_failure = "job " + std::to_string(t.job.value) +
                      (t.task ? "_" + std::to_string(*t.task) : "") + " " + t.state;
      if (t.state == "FAILED") first_failure += " (exit " + std::to_string(t.exit_code) + ")";
    }
  }
  if (failed == 0) {
    summary.status = SlurmWaitStatus::kCompleted;
    summary.message = std::to_string(summary.tasks.size()) + " tasks completed";
  } else {
    summary.status = SlurmWaitStatus::kFailed;
    summary.message = std::to_string(failed) + " of " + std::to_string(summary.tasks.size()) +
                      " tasks did not complete; first: " + first_failure;
    if (!summary.cancelled.empty()) {
      summary.message += "; cancelled " + std::to_string(summary.cancelled.size()) +
                         " job(s) whose afterok dependency failed";
    }
  }
  return summary;
}

}  // namespace semnav::eval
