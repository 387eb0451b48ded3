// The experiment runner with the stub semnav (stub_semnav.h): the experiment file, the plan,
// metrics by table beside the paper's numbers, "not available" tables for failing steps,
// gates (pass, fail, missing), reports, and the sweep grid.

#include "eval/experiments/runner.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/experiments/sweep.h"
#include "nav/core/errors.h"
#include "test/eval/experiments/stub_semnav.h"

namespace semnav::eval {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small experiment over the repository's ci drive configs (read for hashing only).
std::string ExperimentText() {
  const fs::path configs = test::SourceDir() / "configs";
  return "name: stubbed\n"
         "drives:\n"
         "  map_drive: {config: " + (configs / "drives/ci_winter_morning.yaml").string() + "}\n"
         "  test_drive: {config: " + (configs / "drives/ci_spring_morning.yaml").string() +
         ", set: [duration_s=3]}\n"
         "noise:\n"
         "  segnet: {file: " + (configs / "noise/segnet.yaml").string() + "}\n"
         "seeds: [1, 2]\n"
         "tables: [segmentation, resection, gps_denied, odometry]\n"
         "mapping_drive: map_drive\n"
         "test_drives: [test_drive]\n"
         "navigation_noise: segnet\n"
         "segmentation: {noise: [segnet], stride: 5}\n"
         "plots: false\n"
         "paper:\n"
         "  - {table: segmentation, row: segnet, metric: global_accuracy, value: 90.0207}\n"
         "  - {table: odometry, row: test_drive, metric: drift_pct, without: 1.6103, with: 1.5234}\n"
         "  - {table: odometry, row: KITTI, metric: final_error_m, without: 24.6778, with: 23.3461}\n"
         "sweep: {drives: [test_drive], noise: segnet, label_error_rates: [0.0, 0.2], policies: [off, mode]}\n"
         "gates:\n"
         "  odometry_gated_drift_pct: {max: 2.5}\n"
         "  odometry_gated_over_ungated_ate: {max: 1.0}\n"
         "  seg_segnet_global_accuracy_pct: {min: 85}\n";
}

ExperimentOptions Load(const fs::path& dir, const std::vector<std::string>& sets = {},
                       const std::string& text = ExperimentText()) {
  std::ofstream(dir / "experiment.yaml") << text;
  std::vector<ConfigOverride> overrides;
  for (const auto& s : sets) overrides.push_back(ParseConfigOverride(s));
  return LoadExperiment(dir / "experiment.yaml", overrides);
}

RunExperimentOptions StubRun(const fs::path& dir, const fs::path& exe, PlanMode mode = PlanMode::kTables) {
  RunExperimentOptions r;
  r.out_dir = dir / "out";
  r.config_path = dir / "experiment.yaml";
  r.mode = mode;
  r.steps.executable = exe;
  r.steps.common_args = {"--quiet"};
  r.steps.verbose = false;
  r.quiet = true;
  return r;
}

}  // namespace

TEST_CASE("LoadExperiment: malformed experiment files are InputErrors naming the key", "[experiments]") {
  const fs::path dir = test::TempDir("exp_bad");
  const auto bad = [&](const std::string& text, const std::string& expected) {
    INFO(text);
    CHECK_THROWS_WITH(Load(dir, {}, text), Contains(expected));
  };
  bad("name: x\nbogus: 1\n", "bogus");
  bad("drives: [a, b]\n", "drives");
  bad("drives:\n  a: {config: x.yaml, colour: red}\n", "drives.a");
  bad("tables: [odometry]\ntest_drives: [nowhere]\n", "nowhere");
  bad("tables: [histogram]\n", "histogram");
  bad("selection: {with: always}\n", "always");
  bad("gates:\n  x: {}\n", "gates.x");
  bad("gates:\n  x: {max: 1, min: 2}\n", "gates.x");
  bad("- a\n- b\n", "mapping");
  bad("name: [unclosed\n", "experiment.yaml");
}

TEST_CASE("LoadExperiment: every shipped experiment loads and plans", "[experiments]") {
  const fs::path dir = test::TempDir("exp_shipped");
  int files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(test::SourceDir() / "configs" / "experiments")) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path());
    ++files;
    const ExperimentOptions o = LoadExperiment(e.path(), {});
    const PlanMode mode = o.sweep.drives.empty() ? PlanMode::kTables : PlanMode::kSweep;
    const ExperimentPlan plan = BuildExperimentPlan(o, dir / e.path().stem(), mode, "k");
    CHECK(plan.steps.steps().size() > 0);
    if (mode == PlanMode::kTables) CHECK(plan.drive.size() == o.drives.size());
  }
  CHECK(files >= 6);  // ci, ci_street, ci_wheel, label_noise, paper, paper_full
}

TEST_CASE("LoadExperiment: --set reaches the free-key gates and plain fields", "[experiments]") {
  const fs::path dir = test::TempDir("exp_set");
  const ExperimentOptions o =
      Load(dir, {"gates.odometry_gated_drift_pct.max=0.0001", "gates.new_metric.min=3", "seeds=[7]"});
  CHECK(o.gates.at("odometry_gated_drift_pct").max == 0.0001);
  CHECK(o.gates.at("new_metric").min == 3.0);
  CHECK(o.seeds == std::vector<std::uint64_t>{7});
  CHECK(o.drives.at("test_drive").set == std::vector<std::string>{"duration_s=3"});
}

TEST_CASE("RunExperiment: the features table of the test drives, with the map when one is built",
          "[experiments][features]") {
  const fs::path dir = test::TempDir("exp_features");
  const fs::path exe = test::WriteStubSemnav(dir);
  std::string text = ExperimentText();
  text.replace(text.find("tables: [segmentation, resection, gps_denied, odometry]"),
               std::string("tables: [segmentation, resection, gps_denied, odometry]").size(),
               "tables: [odometry, features]\nfeatures: {stride: 7}");
  const ExperimentSummary s = RunExperiment(Load(dir, {}, text), StubRun(dir, exe));
  const nlohmann::json& t = s.metrics["tables"]["features"];
  INFO(t.dump());
  CHECK(t["available"] == true);
  CHECK(t["rows"][0]["ours"]["class.Road"].get<double>() == Approx(30.0));
  CHECK(t["rows"][0]["ours"]["keypoints"].get<double>() == 100.0);
  CHECK_FALSE(t["rows"][0]["ours"].contains("road.shadow_edge"));
  CHECK(s.metrics["metrics"]["features.test_drive.road.surface_pct"].get<double>() == Approx(80.0));
  const std::string calls = Slurp(dir / "calls.log");
  CHECK_THAT(calls, Contains("eval features") && Contains("--stride 7 --json"));
  CHECK_THAT(calls, !Contains("map.sqlite --stride"));  // no map built: no --map
  const std::string md = Slurp(dir / "out" / "report.md");
  CHECK_THAT(md, Contains("Feature census"));
  CHECK_THAT(md, Contains("| test_drive | Road | 30.0 | — |"));
  CHECK_THAT(md, Contains("| test_drive | Road: surface | 80.0 |  |"));
  CHECK_THAT(md, Contains("| test_drive | Road: shadow_edge | — |  |"));

  // With a map in the experiment the census takes it, so it waits for (here: fails with) the map.
  const fs::path dir2 = test::TempDir("exp_features_map");
  const fs::path exe2 = test::WriteStubSemnav(dir2);
  std::string with_map = ExperimentText();
  with_map.replace(with_map.find("odometry]"), std::string("odometry]").size(), "odometry, features]");
  const ExperimentSummary m = RunExperiment(Load(dir2, {}, with_map), StubRun(dir2, exe2));
  const nlohmann::json& tm = m.metrics["tables"]["features"];
  CHECK(tm["available"] == false);
  CHECK_THAT(tm["message"].get<std::string>(), Contains("'map' is not implemented yet"));
  CHECK_THROWS_WITH(Load(dir2, {"features.stride=0"}, with_map), Contains("features.stride"));
}

TEST_CASE("RunExperiment: tables beside the paper, unavailable tables, gates and reports", "[experiments]") {
  const fs::path dir = test::TempDir("exp_run");
  const fs::path exe = test::WriteStubSemnav(dir);
  const ExperimentOptions options = Load(dir);
  const ExperimentSummary s = RunExperiment(options, StubRun(dir, exe));
  // 2 drives, 1 seg, 2x2 odometry, 2 maps (fail), 2x2 localize (skipped), 1 resection (skipped).
  CHECK(s.steps.failed == 2);
  CHECK(s.steps.skipped == 5);
  CHECK(s.steps.ran == 7);
  CHECK(s.exit_code == 0);

  const nlohmann::json& m = s.metrics;
  CHECK(m["metrics"]["odometry_gated_drift_pct"].get<double>() == Approx(2.0));
  CHECK(m["metrics"]["odometry_ungated_drift_pct"].get<double>() == Approx(3.0));
  CHECK(m["metrics"]["odometry_gated_over_ungated_ate"].get<double>() == Approx(0.75));
  CHECK(m["metrics"]["seg_segnet_global_accuracy_pct"].get<double>() == Approx(90.5));
  CHECK_FALSE(m["metrics"].contains("gated_rms_m"));
  const nlohmann::json& odo = m["tables"]["odometry"]["rows"][0];
  CHECK(odo["ours"]["drift_pct"]["improvement_pct"].get<double>() == Approx(100.0 / 3.0));
  CHECK(odo["paper"]["drift_pct"]["with"].get<double>() == Approx(1.5234));
  CHECK(m["tables"]["odometry"]["paper_rows"][0]["row"] == "KITTI");
  CHECK(m["tables"]["gps_denied"]["available"] == false);
  CHECK_THAT(m["tables"]["gps_denied"]["message"].get<std::string>(), Contains("not implemented yet"));
  CHECK(m["tables"]["segmentation"]["rows"][0]["paper"]["global_accuracy"]["value"].get<double>() ==
        Approx(90.0207));

  const fs::path out = dir / "out";
  const std::string md = Slurp(out / "report.md");
  CHECK_THAT(md, Contains("not available (step failed: semnav: internal error: 'map' is not implemented yet)"));
  CHECK_THAT(md, Contains("| test_drive | drift_pct ↓ | 3.000 ± 0.000 | 2.000 ± 0.000 | +33.3 % | 1.610 | 1.523 | +5.4 % |"));
  // Higher-is-better metrics: the improvement is positive when "with" is higher (0.8 -> 0.9),
  // negative when it is lower (recall 1.0 -> 0.95).
  CHECK(odo["ours"]["gate_precision"]["improvement_pct"].get<double>() == Approx(12.5));
  CHECK(odo["ours"]["gate_recall"]["improvement_pct"].get<double>() == Approx(-5.0));
  CHECK(odo["ours"]["final_error_m"]["improvement_pct"].get<double>() == Approx(25.0));
  CHECK(m["tables"]["odometry"]["better"]["gate_recall"] == "higher");
  CHECK(m["tables"]["odometry"]["better"]["drift_pct"] == "lower");
  CHECK_THAT(md, Contains("| test_drive | gate_precision ↑ | 0.800 ± 0.000 | 0.900 ± 0.000 | +12.5 % |"));
  CHECK_THAT(md, Contains("| test_drive | gate_recall ↑ | 1.000 ± 0.000 | 0.950 ± 0.000 | -5.0 % |"));
  CHECK_THAT(md, Contains("positive when with selection is better"));
  CHECK_THAT(m["executable"]["key"].get<std::string>(), Catch::StartsWith("sha256:"));  // the stub script
  CHECK_THAT(Slurp(out / "report.html"), Contains("<table>"));
  CHECK(nlohmann::json::parse(Slurp(out / "metrics.json"))["gates"].size() == 3);
  // Every step counts the frames of its drive (the stub's 3), even one that was skipped.
  for (const nlohmann::json& step : m["steps"]) CHECK(step["frames"] == 3);
  CHECK_THAT(md, Contains("| frames | frames/s |"));

  // The same run again spawns nothing but the failing maps.
  const int calls = test::StubCalls(dir);
  const ExperimentSummary again = RunExperiment(options, StubRun(dir, exe));
  CHECK(again.steps.cached == 7);
  CHECK(test::StubCalls(dir) == calls + 2);
  CHECK(again.metrics["metrics"] == s.metrics["metrics"]);
}

TEST_CASE("RelativeImprovementPct: positive when 'with' is better, whatever the metric's direction",
          "[experiments]") {
  CHECK(*RelativeImprovementPct("rms_m", 2.0, 1.5) == Approx(25.0));
  CHECK(*RelativeImprovementPct("drift_pct", 2.0, 3.0) == Approx(-50.0));
  CHECK(*RelativeImprovementPct("gate_precision", 0.5, 0.6) == Approx(20.0));
  CHECK(*RelativeImprovementPct("gate_recall", 0.8, 0.6) == Approx(-25.0));
  CHECK_FALSE(RelativeImprovementPct("mean_m", 0.0, 1.0).has_value());
  for (const char* m : {"rms_m", "median_m", "p90_m", "mean_m", "std_m", "ate_rmse_m", "drift_pct", "final_error_m"}) {
    CHECK_FALSE(HigherIsBetter(m));
  }
  CHECK(HigherIsBetter("gate_precision"));
  CHECK_THROWS_AS(HigherIsBetter("global_accuracy"), InternalError);  // not a compare-table metric
}

TEST_CASE("RunExperiment: a tightened gate and a missing metric fail with a table", "[experiments]") {
  const fs::path dir = test::TempDir("exp_gate");
  const fs::path exe = test::WriteStubSemnav(dir);
  const ExperimentOptions options =
      Load(dir, {"gates.odometry_gated_drift_pct.max=0.0001", "gates.gated_rms_m.max=5"});
  const ExperimentSummary s = RunExperiment(options, StubRun(dir, exe));
  CHECK(s.exit_code == 1);
  const std::string table = FormatGateTable(s.gates);
  CHECK_THAT(table, Contains("odometry_gated_drift_pct"));
  CHECK_THAT(table, Contains("<= 0.0001"));
  CHECK_THAT(table, Contains("FAIL (missing)"));  // gated_rms_m: no GPS-denied runs yet
  int fails = 0;
  for (const GateResult& g : s.gates) fails += g.pass ? 0 : 1;
  CHECK(fails == 2);
}

TEST_CASE("RunSweep: the grid runs through the cache, one point at a time or all", "[experiments]") {
  const fs::path dir = test::TempDir("exp_sweep");
  const fs::path exe = test::WriteStubSemnav(dir);
  const ExperimentOptions options = Load(dir);
  CHECK(SweepPointCount(options) == 8);  // 1 drive x 2 rates x 2 policies x 2 seeds
  SweepRunOptions run;
  run.config_path = dir / "experiment.yaml";
  run.out_dir = dir / "out";
  run.steps = StubRun(dir, exe).steps;
  run.quiet = true;
  run.point = 3;
  CHECK(RunSweep(options, run) == 0);
  CHECK(test::StubCalls(dir) == 3);  // the drive, nav and eval of one point
  run.point = 8;
  CHECK_THROWS_AS(RunSweep(options, run), InputError);

  const ExperimentSummary s = RunExperiment(options, StubRun(dir, exe, PlanMode::kSweep));
  CHECK(s.steps.cached == 2);
  CHECK(s.steps.ran == 7);
  const nlohmann::json& curves = s.metrics["sweep"]["curves"];
  REQUIRE(curves["mode"].size() == 2);
  CHECK(curves["mode"][1]["label_error_rate"].get<double>() == Approx(0.2));
  CHECK(curves["mode"][1]["ate_rmse_m"]["count"] == 2);
  CHECK(curves["off"][0]["ate_rmse_m"]["mean"].get<double>() == Approx(2.0));
  // Each rate has its own noise config, with the rate in it.
  int noise_files = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "inputs")) {
    noise_files += 1;
    CHECK_THAT(Slurp(e.path()), Contains("label_error_rate"));
  }
  CHECK(noise_files == 2);

  // The labels of the grid points match the plan's order (the Slurm array's task ids).
  const ExperimentPlan plan = BuildExperimentPlan(options, dir / "out", PlanMode::kSweep, "k");
  REQUIRE(plan.sweep.size() == 8);
  for (int i = 0; i < 8; ++i) {
    CHECK(plan.steps.steps()[plan.sweep[static_cast<std::size_t>(i)].step].label ==
          "odometry " + SweepPointLabel(options, i));
  }
  CHECK(SweepPointLabel(options, 3) == "test_drive ler 0 mode seed 2");
  CHECK_THROWS_AS(SweepPointLabel(options, 8), InputError);
}

TEST_CASE("RunSweep: failed points make a local sweep exit 3, after its report", "[experiments]") {
  const fs::path dir = test::TempDir("exp_sweep_fail");
  const fs::path exe = test::WriteStubSemnav(dir);
  ExperimentOptions options = Load(dir);
  options.gates.clear();  // the table gates of ExperimentText have no metric in a sweep
  SweepRunOptions run;
  run.config_path = dir / "experiment.yaml";
  run.out_dir = dir / "out";
  run.steps = StubRun(dir, exe).steps;
  run.quiet = true;
  ::setenv("SEMNAV_STUB_FAIL_DRIVE", "1", 1);
  const int code = RunSweep(options, run);
  ::unsetenv("SEMNAV_STUB_FAIL_DRIVE");
  CHECK(code == 3);
  const std::string md = Slurp(dir / "out" / "report.md");
  CHECK_THAT(md, Contains("Sweep points without numbers"));
  CHECK_THAT(md, Contains("stub drive failure"));
  // Fixed: the next run redoes the drive and every point.
  CHECK(RunSweep(options, run) == 0);
}

}  // namespace semnav::eval
