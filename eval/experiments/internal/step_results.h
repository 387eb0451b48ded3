#pragma once
// Reading the numbers a finished step wrote (its eval.json, seg.json or resection.json) and
// the small statistics the experiment tables put beside them: per-seed values gathered by
// metric, mean, sample standard deviation.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/experiments/runner.h"
#include "eval/experiments/step_cache.h"

namespace semnav::eval::experiments_internal {

/// The JSON file at `path`; empty when it is missing, larger than 64 MiB or not JSON.
std::optional<nlohmann::json> ReadJson(const std::filesystem::path& path);

/// The number at the key path `keys` in `j`; empty when a key is missing or not a number.
std::optional<double> Number(const nlohmann::json& j, const std::vector<std::string>& keys);

/// Why a step's numbers are missing: its failure (or skip) message, or a missing output.
std::string Unavailable(const StepOutcome& o, const std::string& file);

/// One table cell's inputs over seeds.
struct Values {
  std::map<std::string, std::vector<double>> by_metric;  // one entry per seed with a value
  std::string error;                                     // first reason a seed is missing
};

/// Mean of `v`; empty for no values.
std::optional<double> Mean(const std::vector<double>& v);

/// Sample standard deviation (n - 1) of `v`; empty for fewer than two values.
std::optional<double> StdDev(const std::vector<double>& v);

/// `v` as JSON, null when empty.
nlohmann::json Opt(const std::optional<double>& v);

/// (metric name in our tables, path in the step's output JSON)
using MetricPaths = std::vector<std::pair<std::string, std::vector<std::string>>>;

/// The metrics of a nav step's eval.json (ATE statistics, drift, final error, gate).
extern const MetricPaths kNavMetrics;

/// The `metrics` of `file` in the folder of each of `steps` (under key `prefix` when not
/// empty), for the steps that ran or were cached; `plan` is unused.
Values Gather(const std::vector<std::size_t>& steps, const ExperimentPlan& plan,
              const RunStepsSummary& summary, const std::string& file, const MetricPaths& metrics,
              const std::string& prefix = "");

/// The camera frames of the drive folder `drive` (the rows of mav0/cam0/data.csv); empty when
/// the file is missing or unreadable.
std::optional<std::size_t> DriveFrameCount(const std::filesystem::path& drive);

/// A label error rate as step labels and sweep metric names spell it (printf %g).
std::string FormatRate(double r);

}  // namespace semnav::eval::experiments_internal
