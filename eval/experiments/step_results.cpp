#include "eval/experiments/internal/step_results.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>

#include "nav/core/file_io.h"

namespace semnav::eval::experiments_internal {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxResultBytes = std::size_t{64} << 20;

}  // namespace

std::optional<json> ReadJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    return json::parse(ReadFileCapped(path, kMaxResultBytes));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::size_t> DriveFrameCount(const fs::path& drive) {
  std::ifstream in(drive / "mav0" / "cam0" / "data.csv");
  if (!in) return std::nullopt;
  std::size_t rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') ++rows;
  }
  if (in.bad()) return std::nullopt;
  return rows;
}

std::optional<double> Number(const json& j, const std::vector<std::string>& keys) {
  const json* node = &j;
  for (const std::string& k : keys) {
    if (!node->is_object() || !node->contains(k)) return std::nullopt;
    node = &(*node)[k];
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

std::string Unavailable(const StepOutcome& o, const std::string& file) {
  if (o.status == StepStatus::kFailed) return "step failed: " + o.message;
  if (o.status == StepStatus::kSkipped) return "step failed: " + o.message;  // the root cause
  if (o.status == StepStatus::kNotRequested) return "step not run";
  return "step output " + file + " is missing or not JSON";
}

std::optional<double> Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::optional<double> StdDev(const std::vector<double>& v) {
  if (v.size() < 2) return std::nullopt;
  const double m = *Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

const MetricPaths kNavMetrics = {
    {"rms_m", {"ate_rmse_m"}},         {"median_m", {"ate_median_m"}},
    {"p90_m", {"ate_p90_m"}},          {"ate_rmse_m", {"ate_rmse_m"}},
    {"drift_pct", {"drift_pct"}},      {"final_error_m", {"final_error_m"}},
    {"gate_precision", {"gate", "precision"}}, {"gate_recall", {"gate", "recall"}}};

Values Gather(const std::vector<std::size_t>& steps, const ExperimentPlan& plan,
              const RunStepsSummary& summary, const std::string& file, const MetricPaths& metrics,
              const std::string& prefix) {
  Values out;
  for (std::size_t i : steps) {
    const StepOutcome& o = summary.outcomes.at(i);
    std::optional<json> j;
    if (o.status == StepStatus::kRan || o.status == StepStatus::kCached) j = ReadJson(o.dir / file);
    if (!j) {
      if (out.error.empty()) out.error = Unavailable(o, file);
      continue;
    }
    const json& root = prefix.empty() ? *j : (*j)[prefix];
    for (const auto& [name, path] : metrics) {
      if (const auto v = Number(root, path)) out.by_metric[name].push_back(*v);
    }
  }
  (void)plan;
  return out;
}

std::string FormatRate(double r) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", r);
  return buffer;
}

}  // namespace semnav::eval::experiments_internal
