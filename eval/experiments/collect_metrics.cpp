// CollectMetrics (runner.h): metrics.json from the finished steps. The tables come from
// result_tables.cpp; here the step list, the run folders the plots read and the sweep.

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/experiments/internal/result_tables.h"
#include "eval/experiments/internal/step_results.h"
#include "eval/experiments/runner.h"

namespace semnav::eval {
namespace {

using nlohmann::json;
using experiments_internal::CompareTable;
using experiments_internal::DriveFrameCount;
using experiments_internal::FeaturesTable;
using experiments_internal::FormatRate;
using experiments_internal::Gather;
using experiments_internal::kNavMetrics;
using experiments_internal::Mean;
using experiments_internal::Opt;
using experiments_internal::SegmentationTable;
using experiments_internal::StdDev;
using experiments_internal::Values;

json RunsJson(const ExperimentOptions& options, const ExperimentPlan& plan, const RunStepsSummary& summary) {
  json runs = json::array();
  const auto add = [&](const std::string& kind, const std::map<RunKey, std::size_t>& m) {
    for (const auto& [key, step] : m) {
      const auto& [drive, side, seed] = key;
      const StepOutcome& o = summary.outcomes.at(step);
      const bool ok = o.status == StepStatus::kRan || o.status == StepStatus::kCached;
      std::string gate = side;
      if (side == "without") gate = options.selection.without;
      if (side == "with") gate = options.selection.with;
      runs.push_back({{"kind", kind}, {"drive", drive}, {"side", side}, {"gate", gate}, {"seed", seed},
                      {"ok", ok},
                      {"drive_dir", (summary.outcomes.at(plan.drive.at(drive)).dir / "drive").string()},
                      {"run_dir", (o.dir / "run").string()},
                      {"eval", (o.dir / "eval.json").string()}});
    }
  };
  add("odometry", plan.odometry);
  add("localize", plan.localize);
  return runs;
}

json SweepJson(const ExperimentOptions& options, const ExperimentPlan& plan, const RunStepsSummary& summary,
               json& flat) {
  json points = json::array();
  // policy -> rate -> metric -> values over seeds and drives
  std::map<std::string, std::map<double, std::map<std::string, std::vector<double>>>> curves;
  int failed = 0;
  for (const SweepPoint& p : plan.sweep) {
    const Values v = Gather({p.step}, plan, summary, "eval.json", kNavMetrics);
    json point = {{"drive", p.drive}, {"label_error_rate", p.label_error_rate}, {"policy", p.policy},
                  {"seed", p.seed}, {"step", summary.outcomes.at(p.step).dir.string()},
                  {"drive_dir", (summary.outcomes.at(plan.drive.at(p.drive)).dir / "drive").string()},
                  {"run_dir", (summary.outcomes.at(p.step).dir / "run").string()}};
    if (!v.error.empty()) {
      point["error"] = v.error;
      ++failed;
    }
    for (const auto& [m, values] : v.by_metric) {
      point[m] = values.front();
      curves[p.policy][p.label_error_rate][m].push_back(values.front());
    }
    points.push_back(point);
  }
  json curve_json = json::object();
  for (const auto& [policy, by_rate] : curves) {
    for (const auto& [rate, by_metric] : by_rate) {
      json c = {{"label_error_rate", rate}};
      for (const auto& [m, values] : by_metric) {
        c[m] = {{"mean", *Mean(values)},
                {"min", *std::min_element(values.begin(), values.end())},
                {"max", *std::max_element(values.begin(), values.end())},
                {"std", Opt(StdDev(values))},
                {"count", values.size()}};
        flat["sweep." + policy + ".ler" + FormatRate(rate) + "." + m] = *Mean(values);
      }
      curve_json[policy].push_back(c);
    }
  }
  flat["sweep_points"] = static_cast<double>(plan.sweep.size());
  flat["sweep_points_failed"] = static_cast<double>(failed);
  (void)options;
  return {{"points", points}, {"curves", curve_json}};
}

// The camera frames of each step's drive: a drive step's own, else those of its first direct
// input that is a drive step; empty without such a finished drive. Each drive folder is read
// once. A step with a frame stride (features, segmentation) still counts the whole drive:
// frames/s in the report is the rate at which a step gets through a drive.
std::vector<std::optional<std::size_t>> StepFrames(const ExperimentPlan& plan, const RunStepsSummary& summary) {
  const auto& all = plan.steps.steps();
  std::vector<std::optional<std::size_t>> frames(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const StepOutcome& o = summary.outcomes.at(i);
    if (all[i].kind == "drive" && (o.status == StepStatus::kRan || o.status == StepStatus::kCached)) {
      frames[i] = DriveFrameCount(o.dir / "drive");
    }
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].kind == "drive") continue;
    const auto it = std::find_if(all[i].inputs.begin(), all[i].inputs.end(),
                                 [&](std::size_t in) { return all[in].kind == "drive"; });
    if (it != all[i].inputs.end()) frames[i] = frames[*it];
  }
  return frames;
}

}  // namespace

json CollectMetrics(const ExperimentOptions& options, const ExperimentPlan& plan,
                    const RunStepsSummary& summary, PlanMode mode) {
  json metrics;
  metrics["experiment"] = options.name;
  json flat = json::object();
  json steps = json::array();
  const auto& all = plan.steps.steps();
  const std::vector<std::optional<std::size_t>> frames = StepFrames(plan, summary);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const StepOutcome& o = summary.outcomes.at(i);
    json s = {{"label", all[i].label}, {"kind", all[i].kind}, {"hash", all[i].hash},
              {"dir", o.dir.string()}, {"status", StatusName(o.status)}, {"wall_s", o.wall_s},
              {"cpu_s", o.cpu_s}, {"peak_rss_mb", o.peak_rss_mb}};
    if (frames[i]) s["frames"] = *frames[i];
    if (o.status == StepStatus::kSkipped) {
      s["message"] = "needs '" + o.blocked_by + "', which failed: " + o.message;
    } else if (!o.message.empty()) {
      s["message"] = o.message;
    }
    if (o.status == StepStatus::kFailed) s["exit_code"] = o.exit_code;
    steps.push_back(s);
  }
  metrics["steps"] = steps;
  json tables = json::object();
  if (mode == PlanMode::kSweep) {
    metrics["sweep"] = SweepJson(options, plan, summary, flat);
  } else {
    for (const std::string& t : options.tables) {
      if (t == "segmentation") tables[t] = SegmentationTable(options, plan, summary, flat);
      if (t == "features") tables[t] = FeaturesTable(plan, summary, flat);
      if (t == "resection") {
        tables[t] = CompareTable(options, plan, summary, t,
                                 "Table I: camera-resection error against the map (mean/std, m)",
                                 {"mean_m", "std_m"}, flat);
      }
      if (t == "gps_denied") {
        tables[t] = CompareTable(options, plan, summary, t,
                                 "Table II: GPS-denied navigation error (3D RMS, median, 90th percentile, m)",
                                 {"rms_m", "median_m", "p90_m"}, flat);
      }
      if (t == "odometry") {
        tables[t] = CompareTable(options, plan, summary, t,
                                 "Table III: odometry drift rate (%) and final location error (m)",
                                 {"drift_pct", "final_error_m", "ate_rmse_m", "gate_precision", "gate_recall"},
                                 flat);
      }
    }
    metrics["runs"] = RunsJson(options, plan, summary);
  }
  json drives = json::object();
  for (const auto& [name, step] : plan.drive) drives[name] = (summary.outcomes.at(step).dir / "drive").string();
  metrics["drives"] = drives;
  metrics["tables"] = tables;
  metrics["metrics"] = flat;
  metrics["selection"] = {{"without", options.selection.without}, {"with", options.selection.with}};
  return metrics;
}

}  // namespace semnav::eval
