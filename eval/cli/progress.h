#pragma once
// Progress reporting for long commands (drive, map, nav, run, sweep): on a terminal a bar
// redrawn in place with the rate and ETA; otherwise (CI logs, files) a plain line every
// `plain_interval_s` seconds. Writes to stderr so stdout stays machine-readable; silent with
// --quiet.

#include <chrono>
#include <cstdint>
#include <string>

namespace semnav::cli {

/// CPU time of the whole process (all threads) [s]. On a shared machine wall time measures the
/// load of others too; CPU time per item does not.
double ProcessCpuSeconds();

class Progress {
 public:
  /// `what` names the work ("frames"); `total` items expected (> 0).
  Progress(std::string what, std::int64_t total, bool quiet, double plain_interval_s = 10.0);
  ~Progress();

  /// Reports that `done` items are finished (monotonic); redraws when due.
  void Update(std::int64_t done);
  /// Final line with the total time and mean rate.
  void Finish();

 private:
  void Draw(bool final);

  std::string what_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  std::int64_t start_done_ = -1;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  double plain_interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace semnav::cli
