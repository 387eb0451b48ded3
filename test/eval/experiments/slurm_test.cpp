#include "eval/experiments/slurm.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "nav/core/errors.h"
#include "test/eval/experiments/local_cluster.h"
#include "test/support/process.h"

namespace fs = std::filesystem;
using semnav::InputError;
using semnav::eval::SlurmArrayJob;
using semnav::eval::SlurmEnv;
using semnav::eval::SlurmJobId;
using semnav::eval::SlurmTaskState;
using semnav::eval::SlurmWaitStatus;
using semnav::test::LocalCluster;

namespace {

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

const SlurmTaskState* FindTask(const std::vector<SlurmTaskState>& tasks, SlurmJobId job,
                               std::optional<int> task) {
  for (const auto& t : tasks) {
    if (t.job == job && t.task == task) return &t;
  }
  return nullptr;
}

// The array task script: writes out/<task>.txt with its task id; task $1 then exits 3.
void WriteTaskScript(const fs::path& path) {
  std::ofstream out(path);
  out << "#!/bin/sh\n"
         "set -e\n"
         "mkdir -p out\n"
         "echo \"$SLURM_ARRAY_TASK_ID\" > \"out/$SLURM_ARRAY_TASK_ID.txt\"\n"
         "if [ \"$SLURM_ARRAY_TASK_ID\" = \"$1\" ]; then exit 3; fi\n";
  out.close();
  fs::create_directories(path.parent_path() / "logs");  // Slurm does not create --output folders
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
}

SlurmArrayJob TaskArray(const fs::path& work, const std::string& failing_task) {
  SlurmArrayJob job;
  job.name = "semnav-test-array";
  job.script = (work / "task.sh").string();
  job.script_args = {failing_task};
  job.array_size = 4;
  job.cpus_per_task = 1;
  job.time_limit_min = 5;
  job.output_pattern = (work / "logs" / "%A_%a.out").string();
  job.working_dir = work.string();
  return job;
}

SlurmArrayJob Aggregation(const fs::path& work) {
  SlurmArrayJob job;
  job.name = "semnav-test-aggregate";
  // The quotes and the space in the file name check the --wrap quoting on a real shell.
  job.command = {"/bin/sh", "-c", "cat out/0.txt out/1.txt out/2.txt out/3.txt > 'agg regate.txt'"};
  job.output_pattern = (work / "logs" / "aggregate_%j.out").string();
  job.working_dir = work.string();
  return job;
}

}  // namespace

TEST_CASE("SbatchArgv: an array job becomes sbatch --parsable --array with argv kept apart",
          "[slurm]") {
  SlurmArrayJob job;
  job.name = "cells";
  job.script = "/w/run cell.sh";
  job.script_args = {"--config", "a b.yaml"};
  job.array_size = 12;
  job.max_parallel = 3;
  job.cpus_per_task = 2;
  job.memory_mb = 1500;
  job.time_limit_min = 30;
  job.output_pattern = "logs/%A_%a.out";
  job.working_dir = "/w";
  job.partition = "debug";
  const std::vector<std::string> expected = {
      "sbatch",          "--parsable",        "--job-name=cells", "--array=0-11%3",
      "--cpus-per-task=2", "--mem=1500",      "--time=30",        "--output=logs/%A_%a.out",
      "--chdir=/w",      "--partition=debug", "/w/run cell.sh",   "--config",
      "a b.yaml"};
  CHECK(semnav::eval::SbatchArgv(job) == expected);

  const auto dependent = semnav::eval::SbatchArgv(job, SlurmJobId{42});
  REQUIRE(dependent.size() == expected.size() + 1);
  CHECK(dependent[4] == "--dependency=afterok:42");
}

TEST_CASE("SbatchArgv: a single job has no --array and the command goes into --wrap quoted",
          "[slurm]") {
  SlurmArrayJob job;
  job.name = "agg";
  job.command = {"printf", "%s|", "it's", "$HOME", "a;b", ""};
  const auto argv = semnav::eval::SbatchArgv(job);
  for (const auto& a : argv) CHECK(a.rfind("--array", 0) != 0);
  REQUIRE(argv.back().rfind("--wrap=", 0) == 0);
  // The wrap string, run by a real shell, must print exactly the original arguments.
  const std::string wrap = argv.back().substr(7);
  const auto r = semnav::test::RunCommand("/bin/sh -c " + semnav::eval::ShellQuote(wrap));
  REQUIRE(r.exit_code == 0);
  CHECK(r.out == "it's|$HOME|a;b||");
}

TEST_CASE("SbatchArgv: invalid jobs are InputErrors naming the field", "[slurm]") {
  SlurmArrayJob job;
  job.name = "x";
  CHECK_THROWS_WITH(semnav::eval::SbatchArgv(job), Catch::Contains("exactly one of script"));
  job.script = "s.sh";
  job.command = {"true"};
  CHECK_THROWS_WITH(semnav::eval::SbatchArgv(job), Catch::Contains("exactly one of script"));
  job.command.clear();
  job.cpus_per_task = 0;
  CHECK_THROWS_WITH(semnav::eval::SbatchArgv(job), Catch::Contains("cpus_per_task"));
  job.cpus_per_task = 1;
  job.array_size = -1;
  CHECK_THROWS_WITH(semnav::eval::SbatchArgv(job), Catch::Contains("array_size"));
  job.array_size = 2;
  job.name = "two words";
  CHECK_THROWS_WITH(semnav::eval::SbatchArgv(job), Catch::Contains("whitespace"));
  job.name = "ok";
  CHECK_THROWS_AS(semnav::eval::SbatchArgv(job, SlurmJobId{0}), InputError);
  CHECK_NOTHROW(semnav::eval::SbatchArgv(job));
}

TEST_CASE("ParseSbatchJobId and ParseScontrolJobs read Slurm's one-line formats", "[slurm]") {
  CHECK(semnav::eval::ParseSbatchJobId("123\n").value == 123);
  CHECK(semnav::eval::ParseSbatchJobId("77;semnav\n").value == 77);
  CHECK_THROWS_AS(semnav::eval::ParseSbatchJobId("Submitted batch job 5"), InputError);
  CHECK_THROWS_AS(semnav::eval::ParseSbatchJobId(""), InputError);

  const std::string out =
      "JobId=12 ArrayJobId=10 ArrayTaskId=2-3,5%2 JobName=w JobState=PENDING "
      "Reason=Resources Dependency=(null) ExitCode=0:0 RunTime=00:00:00\n"
      "JobId=11 ArrayJobId=10 ArrayTaskId=1 JobName=w JobState=FAILED Reason=NonZeroExitCode "
      "ExitCode=3:0\n"
      "JobId=14 JobName=agg JobState=PENDING Reason=DependencyNeverSatisfied "
      "Dependency=afterok:10_*(failed) ExitCode=0:0\n";
  const auto tasks = semnav::eval::ParseScontrolJobs(out);
  REQUIRE(tasks.size() == 5);
  CHECK(tasks[0].job.value == 10);
  CHECK(tasks[0].task == 2);
  CHECK(tasks[1].task == 3);
  CHECK(tasks[2].task == 5);
  CHECK(tasks[2].state == "PENDING");
  CHECK_FALSE(tasks[2].terminal);
  CHECK(tasks[3].task == 1);
  CHECK(tasks[3].state == "FAILED");
  CHECK(tasks[3].exit_code == 3);
  CHECK(tasks[3].terminal);
  CHECK(tasks[4].job.value == 14);
  CHECK_FALSE(tasks[4].task.has_value());
  CHECK(tasks[4].reason == "DependencyNeverSatisfied");
  CHECK_THROWS_AS(semnav::eval::ParseScontrolJobs("NoSuchField=1\n"), InputError);
}

TEST_CASE("SubmitArray: a missing sbatch is a one-line InputError", "[slurm]") {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  const auto empty_dir = semnav::test::TempDir("slurm_nopath");
  ::setenv("PATH", empty_dir.c_str(), 1);
  SlurmArrayJob job;
  job.name = "x";
  job.command = {"true"};
  std::string message;
  try {
    semnav::eval::SubmitArray(job, SlurmEnv{});
  } catch (const InputError& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  fs::remove_all(empty_dir);
  CHECK_THAT(message, Catch::Contains("'sbatch' not found"));
  CHECK(message.find('\n') == std::string::npos);
}

TEST_CASE("Slurm: a job array with an afterok aggregation runs on the local cluster; a failed "
          "task leaves the aggregation cancelled",
          "[slurm][cluster]") {
  if (const std::string skip = semnav::test::SlurmSkipReason(); !skip.empty()) {
    WARN(skip);
    return;
  }
  LocalCluster cluster;
  const SlurmEnv env = cluster.Env();
  const auto timeout = std::chrono::seconds(120);

  // 1. Four tasks, all succeed; the aggregation job runs after them.
  const auto work = semnav::test::TempDir("slurm_work_ok");
  WriteTaskScript(work / "task.sh");
  const auto t0 = std::chrono::steady_clock::now();
  const SlurmJobId array = semnav::eval::SubmitArray(TaskArray(work, "-1"), env);
  const SlurmJobId aggregate = semnav::eval::SubmitDependent(array, Aggregation(work), env);
  const auto summary = semnav::eval::WaitForJobs({array, aggregate}, timeout, env);
  const double array_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(summary.message);
  REQUIRE(summary.status == SlurmWaitStatus::kCompleted);
  CHECK(summary.tasks.size() == 5);
  CHECK(summary.cancelled.empty());
  std::string expected_aggregate;
  for (int i = 0; i < 4; ++i) {
    CHECK(Slurp(work / "out" / (std::to_string(i) + ".txt")) == std::to_string(i) + "\n");
    expected_aggregate += std::to_string(i) + "\n";
    const auto* t = FindTask(summary.tasks, array, i);
    REQUIRE(t != nullptr);
    CHECK(t->state == "COMPLETED");
  }
  CHECK(Slurp(work / "agg regate.txt") == expected_aggregate);
  std::cerr << "slurm: cluster start " << cluster.StartSeconds() << " s; 4-task array + "
            << "aggregation " << array_seconds << " s\n";

  // 2. Task 2 fails: the aggregation must never run, and is cancelled.
  const auto work_fail = semnav::test::TempDir("slurm_work_fail");
  WriteTaskScript(work_fail / "task.sh");
  const SlurmJobId array2 = semnav::eval::SubmitArray(TaskArray(work_fail, "2"), env);
  const SlurmJobId aggregate2 = semnav::eval::SubmitDependent(array2, Aggregation(work_fail), env);
  const auto failed = semnav::eval::WaitForJobs({array2, aggregate2}, timeout, env);
  INFO(failed.message);
  REQUIRE(failed.status == SlurmWaitStatus::kFailed);
  const auto* t2 = FindTask(failed.tasks, array2, 2);
  REQUIRE(t2 != nullptr);
  CHECK(t2->state == "FAILED");
  CHECK(t2->exit_code == 3);
  for (int i : {0, 1, 3}) {
    const auto* t = FindTask(failed.tasks, array2, i);
    REQUIRE(t != nullptr);
    CHECK(t->state == "COMPLETED");
  }
  REQUIRE(failed.cancelled.size() == 1);
  CHECK(failed.cancelled[0] == aggregate2);
  const auto* agg = FindTask(failed.tasks, aggregate2, std::nullopt);
  REQUIRE(agg != nullptr);
  CHECK(agg->state == "CANCELLED");
  CHECK_FALSE(fs::exists(work_fail / "agg regate.txt"));
  // The controller agrees that the aggregation was cancelled, not run.
  const auto after = semnav::eval::JobStates(aggregate2, env);
  REQUIRE(after.size() == 1);
  CHECK(after[0].state == "CANCELLED");

  fs::remove_all(work);
  fs::remove_all(work_fail);
}
