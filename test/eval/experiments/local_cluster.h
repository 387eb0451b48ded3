#pragma once
// The single-node Slurm of scripts/slurm/local-cluster for tests: started into a fresh state
// folder, stopped (and the folder removed) in all cases. Tests that use it skip themselves
// with a WARN when Slurm is not installed or the process is not root (SlurmSkipReason), and
// hold the ctest RESOURCE_LOCK semnav_local_slurm (test/eval/experiments/CMakeLists.txt).

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "eval/experiments/slurm.h"
#include "test/support/process.h"

namespace semnav::test {

/// True when `program` is an executable file in a folder of $PATH.
inline bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (!dir.empty() && ::access((std::filesystem::path(dir) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

/// Why the local cluster cannot run here ("" = it can): Slurm missing, or not root.
inline std::string SlurmSkipReason() {
  if (!OnPath("sbatch") || !OnPath("slurmctld")) {
    return "sbatch/slurmctld not installed (scripts/setup installs slurm-wlm); skipping";
  }
  if (::geteuid() != 0) return "the local Slurm cluster needs root (munged, slurmd); skipping";
  return "";
}

/// A running local cluster; FAILs the test when it does not start.
class LocalCluster {
 public:
  LocalCluster() : state_dir_(TempDir("slurm")) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = RunCommand(Script() + " start '" + state_dir_.string() + "'");
    start_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.exit_code != 0) {
      Stop();  // FAIL throws out of the constructor, so the destructor would not run
      FAIL("local-cluster start failed (exit " << r.exit_code << "): " << r.err << r.out);
    }
  }
  LocalCluster(const LocalCluster&) = delete;
  LocalCluster& operator=(const LocalCluster&) = delete;
  ~LocalCluster() { Stop(); }
  /// The cluster's slurm.conf, for SLURM_CONF.
  std::filesystem::path Conf() const { return state_dir_ / "slurm.conf"; }
  eval::SlurmEnv Env() const { return eval::SlurmEnv{Conf().string()}; }
  double StartSeconds() const { return start_seconds_; }

 private:
  void Stop() {
    const auto r = RunCommand(Script() + " stop '" + state_dir_.string() + "'");
    if (r.exit_code != 0) std::cerr << "local-cluster stop failed: " << r.err << "\n";
    std::error_code ec;
    std::filesystem::remove_all(state_dir_, ec);
  }
  static std::string Script() { return "'" + (SourceDir() / "scripts/slurm/local-cluster").string() + "'"; }
  std::filesystem::path state_dir_;
  double start_seconds_ = 0.0;
};

}  // namespace semnav::test
