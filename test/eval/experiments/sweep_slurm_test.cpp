// `semnav sweep` end to end with the real executable, locally (--jobs 2) and on the
// single-node Slurm of scripts/slurm/local-cluster (--slurm): a tiny sweep (one 2-second drive
// at 128x96, 2 label-error rates x 2 policies x 1 seed) must give the same numbers both ways,
// in the same step folders (same step hashes, so the Slurm tasks key the binary as the local
// runner does), the points must really have run as array tasks, and a sweep whose points fail
// is exit 3 with each point named. Skipped (WARN) without Slurm or root.

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/experiments/slurm.h"
#include "test/eval/experiments/local_cluster.h"
#include "test/support/process.h"

namespace semnav::test {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using nlohmann::json;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

// A sweep over one tiny drive: `rates` x {off, mode} x seed 1; `scene` is the drive's scene
// (a missing one makes every point's drive step fail).
std::string TinySweep(const fs::path& scene, const std::string& rates = "[0.0, 0.3]") {
  const fs::path configs = SourceDir() / "configs";
  return "name: tiny_sweep\n"
         "drives:\n"
         "  d: {config: " + (configs / "drives/ci_spring_morning.yaml").string() +
         ", set: [duration_s=2, camera.width=128, camera.height=96, scene=" + scene.string() + "]}\n"
         "noise:\n"
         "  segnet: {file: " + (configs / "noise/segnet.yaml").string() + "}\n"
         "odometry_config: " + (configs / "odometry/default.yaml").string() + "\n"
         "seeds: [1]\n"
         "sweep: {drives: [d], noise: segnet, label_error_rates: " + rates + ", policies: [off, mode],\n"
         "        slurm_timeout_min: 20}\n"
         "plots: false\n"
         "gates:\n"
         "  sweep_points_failed: {max: 0}\n";
}

// The sweep section with every path made relative to its OUT folder: what must be identical
// between two OUT folders.
json Relative(json sweep, const fs::path& out) {
  for (json& p : sweep["points"]) {
    for (const char* key : {"step", "drive_dir", "run_dir"}) {
      p[key] = fs::path(p[key].get<std::string>()).lexically_relative(out).string();
    }
  }
  return sweep;
}

}  // namespace

TEST_CASE("semnav sweep: a tiny sweep on the local Slurm cluster has the metrics of the local "
          "--jobs 2 sweep; failing points are exit 3",
          "[experiments][slurm][cluster]") {
  if (const std::string skip = SlurmSkipReason(); !skip.empty()) {
    WARN(skip);
    return;
  }
  const fs::path dir = TempDir("sweep_slurm");
  const fs::path glb = dir / "ci.glb";
  REQUIRE(RunCommand(SemnavExe() + " scene make " + Quote(SourceDir() / "configs/scenes/ci.yaml") + " -o " +
                     Quote(glb) + " --quiet").exit_code == 0);
  std::ofstream(dir / "tiny.yaml") << TinySweep(glb);
  std::ofstream(dir / "broken.yaml") << TinySweep(dir / "no_such_scene.glb", "[0.3]");
  const std::string sweep = SemnavExe() + " sweep " + Quote(dir / "tiny.yaml") + " -o ";

  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const ProcessResult local = RunCommand(sweep + Quote(dir / "local") + " --jobs 2");
  const double local_s = seconds();
  INFO("local: " << local.out << local.err);
  REQUIRE(local.exit_code == 0);
  CHECK_THAT(local.out, Contains("sweep: 4 points; steps: 5 ran"));

  LocalCluster cluster;
  const double cluster_s = seconds();
  const std::string env = "SLURM_CONF=" + Quote(cluster.Conf()) + " ";
  const ProcessResult slurm = RunCommand(env + sweep + Quote(dir / "slurm") + " --slurm");
  INFO("slurm: " << slurm.out << slurm.err);
  REQUIRE(slurm.exit_code == 0);
  CHECK_THAT(slurm.out, Contains("sweep_points_failed"));
  const double slurm_s = seconds();

  // It went through sbatch: an array of 4 tasks and an aggregation job, all COMPLETED, one log
  // per task, and the aggregation found every step done by the tasks.
  std::smatch ids;
  const std::regex submitted("submitted 4 points as Slurm array ([0-9]+), aggregation job ([0-9]+)");
  REQUIRE(std::regex_search(slurm.err, ids, submitted));
  const eval::SlurmJobId array{std::stoll(ids[1])};
  const eval::SlurmJobId aggregate{std::stoll(ids[2])};
  const auto tasks = eval::JobStates(array, cluster.Env());
  REQUIRE(tasks.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(tasks[static_cast<std::size_t>(i)].task == i);
    CHECK(tasks[static_cast<std::size_t>(i)].state == "COMPLETED");
    CHECK(fs::is_regular_file(dir / "slurm/slurm" / ("point_" + ids[1].str() + "_" + std::to_string(i) + ".out")));
  }
  CHECK(eval::JobStates(aggregate, cluster.Env()).at(0).state == "COMPLETED");
  CHECK_THAT(Slurp(dir / "slurm/slurm" / ("aggregate_" + ids[2].str() + ".out")),
             Contains("steps: 0 ran, 5 cached, 0 failed"));

  // The same numbers, byte for byte, in the same step folders.
  const json a = json::parse(Slurp(dir / "local/metrics.json"));
  const json b = json::parse(Slurp(dir / "slurm/metrics.json"));
  const json sweep_a = Relative(a["sweep"], dir / "local");
  const json sweep_b = Relative(b["sweep"], dir / "slurm");
  CHECK(sweep_a["curves"].dump() == sweep_b["curves"].dump());
  CHECK(sweep_a["points"].dump() == sweep_b["points"].dump());
  CHECK(a["metrics"].dump() == b["metrics"].dump());
  CHECK(a["executable"] == b["executable"]);
  // ... and they are numbers, not four empty points.
  REQUIRE(sweep_a["points"].size() == 4);
  for (const json& p : sweep_a["points"]) {
    CHECK_FALSE(p.contains("error"));
    CHECK(p["ate_rmse_m"].is_number());
    CHECK(p["gate_precision"].is_number());
  }
  for (const char* policy : {"off", "mode"}) {
    REQUIRE(sweep_a["curves"][policy].size() == 2);
    CHECK(sweep_a["curves"][policy][1]["label_error_rate"].get<double>() == Approx(0.3));
    CHECK(sweep_a["curves"][policy][1]["ate_rmse_m"]["count"] == 1);
  }
  // The label noise reaches the gated runs: with perfect and with 30 % wrong labels the gate
  // (policy mode: points 1 and 3) decides differently.
  CHECK(sweep_a["points"][1]["policy"] == "mode");
  CHECK(sweep_a["points"][1]["gate_precision"] != sweep_a["points"][3]["gate_precision"]);

  // Every point's drive fails: each task FAILs, the aggregation is cancelled, exit 3 with the
  // points named and their error.
  const ProcessResult broken =
      RunCommand(env + SemnavExe() + " sweep " + Quote(dir / "broken.yaml") + " -o " + Quote(dir / "broken") + " --slurm");
  INFO("broken: " << broken.out << broken.err);
  CHECK(broken.exit_code == 3);
  CHECK_THAT(broken.err, Contains("sweep point 0 (d ler 0.3 off seed 1): Slurm task FAILED exit 3"));
  CHECK_THAT(broken.err, Contains("sweep point 1 (d ler 0.3 mode seed 1): Slurm task FAILED exit 3"));
  CHECK_THAT(broken.err, Contains("2 of 2 points failed"));
  CHECK_THAT(broken.err, Contains("no_such_scene.glb"));
  CHECK_FALSE(fs::exists(dir / "broken/metrics.json"));  // the aggregation never ran

  std::cerr << "sweep_slurm: local sweep " << local_s << " s, cluster start " << cluster_s - local_s
            << " s, Slurm sweep " << slurm_s - cluster_s << " s, failing Slurm sweep " << seconds() - slurm_s << " s\n";
  fs::remove_all(dir);
}

}  // namespace semnav::test
