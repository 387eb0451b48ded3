#include "eval/experiments/runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <sstream>

#include "eval/experiments/report.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"
#include "nav/core/sha256.h"
#include "sim/drive/drive_options.h"
#include "sim/segmentation/segmentation_noise_options.h"

namespace semnav::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxResultBytes = std::size_t{64} << 20;

std::vector<ConfigOverride> ParseSets(const std::vector<std::string>& sets, const std::string& key) {
  std::vector<ConfigOverride> out;
  for (const std::string& s : sets) {
    try {
      out.push_back(ParseConfigOverride(s));
    } catch (const InputError& e) {
      throw InputError(key + ": " + e.what());
    }
  }
  return out;
}

// The files `semnav drive CONFIG --set ...` reads besides CONFIG (sim/drive PrepareDrive):
// the scene, the IMU and GPS profiles and the segmentation preset.
std::vector<fs::path> DriveInputs(const fs::path& config, const std::vector<ConfigOverride>& sets) {
  const auto o = LoadOptions<sim::DriveOptions>(config, sets);
  const fs::path folder = config.parent_path();
  const fs::path configs = folder / o.configs_dir;
  return {folder / o.scene, configs / "sensors" / ("imu_" + o.imu.profile + ".yaml"),
          configs / "sensors" / ("gps_" + o.gps.profile + ".yaml"),
          configs / "noise" / (o.segmentation.preset + ".yaml")};
}

// Writes the effective noise config of preset `name` (+ `extra` overrides) into
// out_dir/inputs, named by its content hash; returns the path.
fs::path MaterializeNoise(const ExperimentOptions& options, const std::string& name,
                          const std::vector<std::string>& extra, const fs::path& out_dir) {
  const ExperimentNoise& preset = options.noise.at(name);
  std::vector<std::string> sets = preset.set;
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto noise = LoadOptions<sim::SegmentationNoiseOptions>(options.Resolve(preset.file),
                                                          ParseSets(sets, "noise." + name + ".set"));
  noise.Validate();
  const std::string yaml = EffectiveConfigYaml(noise);
  const fs::path path = out_dir / "inputs" / ("noise-" + name + "-" + Sha256Hex(yaml).substr(0, 16) + ".yaml");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) WriteFileAtomic(path, yaml);
  return path;
}

std::string SeedText(std::uint64_t seed) { return std::to_string(seed); }

std::string FormatRate(double r) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", r);
  return buffer;
}

// Appends "--noise FILE --seed S" (or nothing for perfect labels) and "--config C" (or
// nothing for "": the command's defaults).
void AddNavInputs(std::vector<StepArg>& args, const std::optional<fs::path>& noise, std::uint64_t seed,
                  const ExperimentOptions& options, const std::string& config) {
  if (noise) {
    args.push_back(Lit("--noise"));
    args.push_back(FileArg(*noise));
    args.push_back(Lit("--seed"));
    args.push_back(Lit(SeedText(seed)));
  }
  if (!config.empty()) {
    args.push_back(Lit("--config"));
    args.push_back(FileArg(options.Resolve(config)));
  }
}

std::optional<json> ReadJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    return json::parse(ReadFileCapped(path, kMaxResultBytes));
  } catch (const std::exception&) {
    return std::nullopt;
  }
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

// Why a step's numbers are missing: its failure (or skip) message, or a missing output.
std::string Unavailable(const StepOutcome& o, const std::string& file) {
  if (o.status == StepStatus::kFailed) return "step failed: " + o.message;
  if (o.status == StepStatus::kSkipped) return "step failed: " + o.message;  // the root cause
  if (o.status == StepStatus::kNotRequested) return "step not run";
  return "step output " + file + " is missing or not JSON";
}

struct Values {
  std::map<std::string, std::vector<double>> by_metric;  // one entry per seed with a value
  std::string error;                                     // first reason a seed is missing
};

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

// (metric name in our tables, path in the step's output JSON)
using MetricPaths = std::vector<std::pair<std::string, std::vector<std::string>>>;

const MetricPaths kNavMetrics = {
    {"rms_m", {"ate_rmse_m"}},         {"median_m", {"ate_median_m"}},
    {"p90_m", {"ate_p90_m"}},          {"ate_rmse_m", {"ate_rmse_m"}},
    {"drift_pct", {"drift_pct"}},      {"final_error_m", {"final_error_m"}},
    {"gate_precision", {"gate", "precision"}}, {"gate_recall", {"gate", "recall"}}};

Values Gather(const std::vector<std::size_t>& steps, const ExperimentPlan& plan,
              const RunStepsSummary& summary, const std::string& file, const MetricPaths& metrics,
              const std::string& prefix = "") {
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


// A paper number (segmentation `value`, else without/with) for table/row/metric.
const PaperValue* FindPaper(const ExperimentOptions& options, const std::string& table,
                            const std::string& row, const std::string& metric) {
  for (const PaperValue& p : options.paper) {
    if (p.table == table && p.row == row && p.metric == metric) return &p;
  }
  return nullptr;
}

json PaperPair(const PaperValue* p) {
  if (p == nullptr) return nullptr;
  json j = {{"without", std::isnan(p->without) ? json(nullptr) : json(p->without)},
            {"with", std::isnan(p->with) ? json(nullptr) : json(p->with)}};
  if (!std::isnan(p->without) && !std::isnan(p->with)) {
    if (const auto pct = RelativeImprovementPct(p->metric, p->without, p->with)) j["improvement_pct"] = *pct;
  }
  return j;
}

// The paper's rows of `table` that match none of our rows (e.g. the paper's KITTI rows).
json PaperOnlyRows(const ExperimentOptions& options, const std::string& table,
                   const std::vector<std::string>& our_rows, const std::vector<std::string>& metrics) {
  json rows = json::array();
  std::vector<std::string> seen;
  for (const PaperValue& p : options.paper) {
    if (p.table != table || std::find(our_rows.begin(), our_rows.end(), p.row) != our_rows.end() ||
        std::find(seen.begin(), seen.end(), p.row) != seen.end()) {
      continue;
    }
    seen.push_back(p.row);
    json row = {{"row", p.row}, {"paper", json::object()}};
    for (const std::string& m : metrics) {
      const PaperValue* v = FindPaper(options, table, p.row, m);
      if (v == nullptr) continue;
      row["paper"][m] = table == "segmentation"
                            ? json({{"value", std::isnan(v->value) ? json(nullptr) : json(v->value)}})
                            : PaperPair(v);
    }
    rows.push_back(row);
  }
  return rows;
}

// A without/with table over the test drives (odometry, gps_denied, resection).
json CompareTable(const ExperimentOptions& options, const ExperimentPlan& plan,
                  const RunStepsSummary& summary, const std::string& table, const std::string& title,
                  const std::vector<std::string>& metrics, json& flat) {
  json t = {{"title", title}, {"compare", true}, {"metrics", metrics}, {"rows", json::array()}};
  for (const std::string& m : metrics) t["better"][m] = HigherIsBetter(m) ? "higher" : "lower";
  std::map<std::string, std::map<std::string, std::vector<double>>> side_means;  // side -> metric
  std::string first_error;
  for (const std::string& drive : options.test_drives) {
    json row = {{"row", drive}, {"ours", json::object()}, {"paper", json::object()}};
    std::map<std::string, Values> sides;
    for (const std::string side : {"without", "with"}) {
      std::vector<std::size_t> steps;
      if (table == "resection") {
        if (plan.resection.contains(drive)) steps.push_back(plan.resection.at(drive));
        const MetricPaths paths = {{"mean_m", {"mean_m"}}, {"std_m", {"std_m"}},
                                   {"median_m", {"median_m"}}, {"p90_m", {"p90_m"}}};
        sides[side] = Gather(steps, plan, summary, "resection.json", paths,
                             side == std::string("with") ? "with_selection" : "without_selection");
        continue;
      }
      const auto& runs = table == "odometry" ? plan.odometry : plan.localize;
      for (std::uint64_t seed : options.seeds) {
        const auto it = runs.find({drive, side, seed});
        if (it != runs.end()) steps.push_back(it->second);
      }
      sides[side] = Gather(steps, plan, summary, "eval.json", kNavMetrics);
    }
    std::string error = sides["without"].error.empty() ? sides["with"].error : sides["without"].error;
    bool any = false;
    for (const std::string& m : metrics) {
      json cell = json::object();
      std::optional<double> values[2];
      int k = 0;
      for (const std::string side : {"without", "with"}) {
        const auto& v = sides[side].by_metric[m];
        values[k] = Mean(v);
        cell[side] = Opt(values[k]);
        if (v.size() > 1) cell[side + std::string("_std")] = Opt(StdDev(v));
        if (values[k]) {
          flat[table + "." + drive + "." + side + "." + m] = *values[k];
          side_means[side][m].push_back(*values[k]);
          any = true;
        }
        ++k;
      }
      if (values[0] && values[1]) {
        if (const auto pct = RelativeImprovementPct(m, *values[0], *values[1])) cell["improvement_pct"] = *pct;
      }
      row["ours"][m] = cell;
      if (const PaperValue* p = FindPaper(options, table, drive, m)) row["paper"][m] = PaperPair(p);
    }
    if (!any) row["error"] = error.empty() ? "no numbers in the step outputs" : error;
    if (!any && first_error.empty()) first_error = row["error"].get<std::string>();
    if (any && !error.empty()) row["note"] = "some seeds missing: " + error;
    t["rows"].push_back(row);
  }
  t["paper_rows"] = PaperOnlyRows(options, table, options.test_drives, metrics);
  bool available = false;
  for (const json& r : t["rows"]) available = available || !r.contains("error");
  t["available"] = available;
  if (!available) t["message"] = first_error;

  // Summary metrics over the test drives (means), what the gates name.
  const std::string prefix = table == "gps_denied" ? "" : table + "_";
  for (const std::string& m : metrics) {
    const auto with = Mean(side_means["with"][m]);
    const auto without = Mean(side_means["without"][m]);
    if (with) flat[prefix + "gated_" + m] = *with;
    if (without) flat[prefix + "ungated_" + m] = *without;
    if (with && without && *without != 0.0) {
      std::string ratio_name = m;
      if (m == "ate_rmse_m") ratio_name = "ate";
      else if (m == "drift_pct") ratio_name = "drift";
      else if (m == "final_error_m") ratio_name = "final_error";
      else if (m == "rms_m") ratio_name = "rms";
      else if (m == "median_m") ratio_name = "median";
      else if (m == "p90_m") ratio_name = "p90";
      else if (m == "mean_m") ratio_name = "mean";
      else if (m == "std_m") ratio_name = "std";
      flat[prefix + "gated_over_ungated_" + ratio_name] = *with / *without;
    }
  }
  return t;
}

json SegmentationTable(const ExperimentOptions& options, const ExperimentPlan& plan,
                       const RunStepsSummary& summary, json& flat) {
  const std::vector<std::string> metrics = {"global_accuracy", "class_average_accuracy", "mean_iou",
                                            "error_rate"};
  json t = {{"title", "Segmentation noise vs the paper's SegNet rows (global accuracy, class average, "
                      "mean IoU in %)"},
            {"compare", false},
            {"metrics", metrics},
            {"rows", json::array()}};
  std::vector<std::string> our_rows;
  std::string first_error;
  std::map<std::string, std::map<std::string, std::vector<double>>> by_noise;
  for (const auto& [key, step] : plan.seg) {
    const auto& [drive, noise] = key;
    const MetricPaths paths = {{"global_accuracy", {"global_accuracy"}},
                               {"class_average_accuracy", {"class_average_accuracy"}},
                               {"mean_iou", {"mean_iou"}},
                               {"error_rate", {"error_rate"}}};
    const Values v = Gather({step}, plan, summary, "seg.json", paths);
    json row = {{"row", noise + " (" + drive + ")"}, {"key", noise}, {"drive", drive},
                {"ours", json::object()}, {"paper", json::object()}};
    our_rows.push_back(noise);
    if (!v.error.empty()) {
      row["error"] = v.error;
      if (first_error.empty()) first_error = v.error;
    }
    for (const std::string& m : metrics) {
      const auto it = v.by_metric.find(m);
      if (it == v.by_metric.end() || it->second.empty()) continue;
      const double pct = 100.0 * it->second.front();
      row["ours"][m] = {{"value", pct}};
      flat["seg." + drive + "." + noise + "." + m + "_pct"] = pct;
      by_noise[noise][m].push_back(pct);
      if (const PaperValue* p = FindPaper(options, "segmentation", noise, m); p && !std::isnan(p->value)) {
        row["paper"][m] = {{"value", p->value}};
        row["ours"][m]["difference"] = pct - p->value;
      }
    }
    t["rows"].push_back(row);
  }
  for (const auto& [noise, metrics_of] : by_noise) {
    for (const auto& [m, values] : metrics_of) flat["seg_" + noise + "_" + m + "_pct"] = *Mean(values);
  }
  t["paper_rows"] = PaperOnlyRows(options, "segmentation", our_rows, metrics);
  bool available = false;
  for (const json& r : t["rows"]) available = available || !r.contains("error");
  t["available"] = available;
  if (!available) t["message"] = first_error.empty() ? "no segmentation steps" : first_error;
  return t;
}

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

}  // namespace

bool HigherIsBetter(const std::string& metric) {
  static const std::vector<std::string> kHigher = {"gate_precision", "gate_recall"};
  static const std::vector<std::string> kLower = {"rms_m",     "median_m",   "p90_m",         "mean_m",
                                                  "std_m",     "ate_rmse_m", "drift_pct",     "final_error_m"};
  if (std::find(kHigher.begin(), kHigher.end(), metric) != kHigher.end()) return true;
  if (std::find(kLower.begin(), kLower.end(), metric) != kLower.end()) return false;
  throw InternalError("HigherIsBetter: no direction known for table metric '" + metric + "'");
}

std::optional<double> RelativeImprovementPct(const std::string& metric, double without, double with) {
  const bool higher = HigherIsBetter(metric);
  if (without == 0.0) return std::nullopt;
  return 100.0 * (higher ? with - without : without - with) / without;
}

ExperimentPlan BuildExperimentPlan(const ExperimentOptions& options, const fs::path& out_dir, PlanMode mode,
                                   const std::string& executable_key) {
  ExperimentPlan plan(executable_key);
  const auto drive_step = [&](const std::string& name) {
    if (const auto it = plan.drive.find(name); it != plan.drive.end()) return it->second;
    const ExperimentDrive& d = options.drives.at(name);
    const fs::path config = options.Resolve(d.config);
    const auto sets = ParseSets(d.set, "drives." + name + ".set");
    Step step;
    step.kind = "drive";
    step.label = "drive " + name;
    StepCommand c;
    c.args = {Lit("drive"), FileArg(config, DriveInputs(config, sets)), Lit("-o"), OwnDir("/drive")};
    for (const std::string& s : d.set) {
      c.args.push_back(Lit("--set"));
      c.args.push_back(Lit(s));
    }
    c.stdout_file = "drive.log";
    step.commands.push_back(std::move(c));
    const std::size_t index = plan.steps.Add(std::move(step));
    plan.drive[name] = index;
    return index;
  };
  std::map<std::string, fs::path> noise_files;
  const auto noise_file = [&](const std::string& name) -> std::optional<fs::path> {
    if (name.empty()) return std::nullopt;
    if (!noise_files.contains(name)) noise_files[name] = MaterializeNoise(options, name, {}, out_dir);
    return noise_files[name];
  };
  const auto gate_of = [&](const std::string& side) {
    return side == "without" ? options.selection.without : options.selection.with;
  };
  const auto nav_step = [&](const std::string& kind, const std::string& drive, const std::string& gate,
                            const std::optional<fs::path>& noise, std::uint64_t seed,
                            std::optional<std::size_t> map, const std::string& label) {
    const std::size_t d = drive_step(drive);
    Step step;
    step.kind = kind;
    step.label = label;
    StepCommand nav;
    nav.args = {Lit("nav"), InputDir(d, "/drive")};
    if (map) {
      nav.args.push_back(Lit("--map"));
      nav.args.push_back(InputDir(*map, "/map.sqlite"));
    }
    nav.args.insert(nav.args.end(), {Lit("-o"), OwnDir("/run"), Lit("--gate"), Lit(gate)});
    AddNavInputs(nav.args, noise, seed, options,
                 map ? options.localization_config : options.odometry_config);
    nav.stdout_file = "nav.log";
    StepCommand ev;
    ev.args = {Lit("eval"), OwnDir("/run"), Lit("--json")};
    ev.stdout_file = "eval.json";
    step.commands = {nav, ev};
    return plan.steps.Add(std::move(step));
  };

  if (mode == PlanMode::kSweep) {
    if (options.sweep.drives.empty() || options.sweep.label_error_rates.empty() ||
        options.sweep.policies.empty() || options.sweep.noise.empty()) {
      throw InputError("sweep: give drives, noise, label_error_rates and policies");
    }
    for (const std::string& drive : options.sweep.drives) {
      for (double rate : options.sweep.label_error_rates) {
        const fs::path noise = MaterializeNoise(options, options.sweep.noise,
                                                {"label_error_rate=" + FormatRate(rate)}, out_dir);
        for (const std::string& policy : options.sweep.policies) {
          for (std::uint64_t seed : options.seeds) {
            SweepPoint p{drive, rate, policy, seed, 0};
            p.step = nav_step("odometry", drive, policy, noise, seed, std::nullopt,
                              "odometry " + drive + " ler " + FormatRate(rate) + " " + policy + " seed " +
                                  SeedText(seed));
            plan.sweep.push_back(p);
          }
        }
      }
    }
    return plan;
  }

  const auto has_table = [&](const std::string& t) {
    return std::find(options.tables.begin(), options.tables.end(), t) != options.tables.end();
  };
  if (has_table("segmentation")) {
    const auto& drives = options.segmentation.drives.empty() ? options.test_drives : options.segmentation.drives;
    std::vector<std::string> presets = options.segmentation.noise;
    if (presets.empty()) presets.push_back(options.navigation_noise);
    for (const std::string& drive : drives) {
      for (const std::string& preset : presets) {
        const std::size_t d = drive_step(drive);
        Step step;
        step.kind = "seg";
        step.label = "seg " + drive + " " + preset;
        StepCommand c;
        c.args = {Lit("eval"),    Lit("seg"),   InputDir(d, "/drive"),
                  Lit("--noise"), FileArg(*noise_file(preset)),
                  Lit("--seed"),  Lit(SeedText(options.seeds.front())),
                  Lit("--stride"), Lit(std::to_string(options.segmentation.stride)), Lit("--json")};
        c.stdout_file = "seg.json";
        step.commands.push_back(std::move(c));
        plan.seg[{drive, preset}] = plan.steps.Add(std::move(step));
      }
    }
  }
  const std::optional<fs::path> nav_noise = noise_file(options.navigation_noise);
  if (has_table("odometry")) {
    for (const std::string& drive : options.test_drives) {
      for (const std::string side : {"without", "with"}) {
        for (std::uint64_t seed : options.seeds) {
          plan.odometry[{drive, side, seed}] =
              nav_step("odometry", drive, gate_of(side), nav_noise, seed, std::nullopt,
                       "odometry " + drive + " " + gate_of(side) + " seed " + SeedText(seed));
        }
      }
    }
  }
  if (has_table("resection") || has_table("gps_denied")) {
    const std::size_t d = drive_step(options.mapping_drive);
    for (const std::string side : {"without", "with"}) {
      Step step;
      step.kind = "map";
      step.label = "map " + options.mapping_drive + " " + gate_of(side);
      StepCommand c;
      c.args = {Lit("map"), InputDir(d, "/drive"), Lit("-o"), OwnDir("/map.sqlite"), Lit("--gate"),
                Lit(gate_of(side))};
      AddNavInputs(c.args, nav_noise, options.seeds.front(), options, options.mapping_config);
      c.stdout_file = "map.log";
      step.commands.push_back(std::move(c));
      plan.map[side] = plan.steps.Add(std::move(step));
    }
  }
  if (has_table("gps_denied")) {
    for (const std::string& drive : options.test_drives) {
      for (const std::string side : {"without", "with"}) {
        for (std::uint64_t seed : options.seeds) {
          plan.localize[{drive, side, seed}] =
              nav_step("localize", drive, gate_of(side), nav_noise, seed, plan.map.at(side),
                       "localize " + drive + " " + gate_of(side) + " seed " + SeedText(seed));
        }
      }
    }
  }
  if (has_table("resection")) {
    for (const std::string& drive : options.test_drives) {
      const std::size_t d = drive_step(drive);
      Step step;
      step.kind = "resection";
      step.label = "resection " + drive;
      StepCommand c;
      // The eval itself compares without/with selection, on the map built without the gate
      // (every landmark, with its class).
      c.args = {Lit("eval"), Lit("resection"), InputDir(d, "/drive"), Lit("--map"),
                InputDir(plan.map.at("without"), "/map.sqlite"), Lit("--json")};
      c.stdout_file = "resection.json";
      step.commands.push_back(std::move(c));
      plan.resection[drive] = plan.steps.Add(std::move(step));
    }
  }
  return plan;
}

json CollectMetrics(const ExperimentOptions& options, const ExperimentPlan& plan,
                    const RunStepsSummary& summary, PlanMode mode) {
  json metrics;
  metrics["experiment"] = options.name;
  json flat = json::object();
  json steps = json::array();
  const auto& all = plan.steps.steps();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const StepOutcome& o = summary.outcomes.at(i);
    json s = {{"label", all[i].label}, {"kind", all[i].kind}, {"hash", all[i].hash},
              {"dir", o.dir.string()}, {"status", StatusName(o.status)}, {"wall_s", o.wall_s},
              {"cpu_s", o.cpu_s}};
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

std::vector<GateResult> EvaluateGates(const ExperimentOptions& options, const json& metrics) {
  std::vector<GateResult> out;
  const json& flat = metrics.contains("metrics") ? metrics["metrics"] : json::object();
  for (const auto& [metric, gate] : options.gates) {
    std::optional<double> value;
    if (flat.contains(metric) && flat[metric].is_number()) value = flat[metric].get<double>();
    const auto add = [&](const std::string& op, double threshold) {
      GateResult r{metric, op, threshold, value, false};
      if (value) r.pass = op == "max" ? *value <= threshold : *value >= threshold;
      out.push_back(r);
    };
    if (!std::isnan(gate.max)) add("max", gate.max);
    if (!std::isnan(gate.min)) add("min", gate.min);
  }
  return out;
}

std::string FormatGateTable(const std::vector<GateResult>& gates) {
  std::ostringstream os;
  std::size_t width = 4;
  for (const GateResult& g : gates) width = std::max(width, g.metric.size());
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-14s  %-14s  %s\n", static_cast<int>(width), "gate", "threshold",
                "value", "result");
  os << line;
  for (const GateResult& g : gates) {
    char threshold[64], value[64];
    std::snprintf(threshold, sizeof threshold, "%s %.6g", g.op == "max" ? "<=" : ">=", g.threshold);
    if (g.value) std::snprintf(value, sizeof value, "%.6g", *g.value);
    else std::snprintf(value, sizeof value, "-");
    std::snprintf(line, sizeof line, "%-*s  %-14s  %-14s  %s\n", static_cast<int>(width), g.metric.c_str(),
                  threshold, value, !g.value ? "FAIL (missing)" : g.pass ? "pass" : "FAIL");
    os << line;
  }
  return os.str();
}

json GatesJson(const std::vector<GateResult>& gates) {
  json out = json::array();
  for (const GateResult& g : gates) {
    out.push_back({{"metric", g.metric}, {"op", g.op}, {"threshold", g.threshold}, {"value", Opt(g.value)},
                   {"result", !g.value ? "missing" : g.pass ? "pass" : "fail"}});
  }
  return out;
}

void WriteOutputs(const ExperimentOptions& options, const fs::path& out_dir, json& metrics, bool quiet) {
  WriteFileAtomic(out_dir / "metrics.json", metrics.dump(2) + "\n");
  metrics["plots"] = options.plots ? RunPlotScript(options, out_dir, quiet)
                                   : json({{"note", "plots are off (plots: false)"}, {"files", json::array()}});
  WriteFileAtomic(out_dir / "metrics.json", metrics.dump(2) + "\n");
  WriteFileAtomic(out_dir / "report.md", ReportMarkdown(metrics));
  WriteFileAtomic(out_dir / "report.html", ReportHtml(metrics, out_dir));
}

ExperimentSummary RunExperiment(const ExperimentOptions& options, const RunExperimentOptions& run) {
  const fs::path out = fs::absolute(run.out_dir).lexically_normal();
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output folder: " + ec.message());
  WriteFileAtomic(out / "experiment.yaml", ExperimentYaml(options));
  const fs::path exe = StepExecutable(run.steps.executable);
  const std::string executable_key = ExecutableKey(exe);
  const ExperimentPlan plan = BuildExperimentPlan(options, out, run.mode, executable_key);
  ExperimentSummary summary;
  summary.steps = RunSteps(plan.steps, out, run.steps);
  summary.metrics = CollectMetrics(options, plan, summary.steps, run.mode);
  summary.metrics["executable"] = {{"key", executable_key}};
  summary.metrics["config"] = fs::absolute(run.config_path).lexically_normal().string();
  summary.gates = EvaluateGates(options, summary.metrics);
  summary.metrics["gates"] = GatesJson(summary.gates);
  WriteOutputs(options, out, summary.metrics, run.quiet);
  const bool all_pass =
      std::all_of(summary.gates.begin(), summary.gates.end(), [](const GateResult& g) { return g.pass; });
  summary.exit_code = all_pass ? 0 : 1;
  return summary;
}

}  // namespace semnav::eval
