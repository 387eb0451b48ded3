// `semnav run` end to end with the real executable on a tiny experiment: one 2-second drive
// at 128x96 and its segmentation table (the cheap steps), then the cache, a tightened gate
// (exit 1 and the table) and malformed experiment files (exit 2).

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test/support/process.h"

namespace semnav::test {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("semnav run: a tiny experiment, cached on rerun, gated with --set", "[experiments][cli]") {
  const fs::path dir = TempDir("run_cli");
  const fs::path configs = SourceDir() / "configs";
  const fs::path glb = dir / "ci.glb";
  REQUIRE(RunCommand(SemnavExe() + " scene make " + Quote(configs / "scenes/ci.yaml") + " -o " + Quote(glb) +
                     " --quiet").exit_code == 0);
  std::ofstream(dir / "tiny.yaml")
      << "name: tiny\n"
         "drives:\n"
         "  d: {config: " << (configs / "drives/ci_spring_morning.yaml").string()
      << ", set: [duration_s=2, camera.width=128, camera.height=96, scene=" << glb.string()
      << ", output.export_labels=true]}\n"
         "noise:\n"
         "  segnet: {file: " << (configs / "noise/segnet.yaml").string() << "}\n"
         "tables: [segmentation]\n"
         "segmentation: {drives: [d], noise: [segnet], stride: 4}\n"
         "plot_script: " << (SourceDir() / "scripts/report_plots.py").string() << "\n"
         "paper:\n"
         "  - {table: segmentation, row: segnet, metric: global_accuracy, value: 90.0207}\n"
         "gates:\n"
         "  seg_segnet_global_accuracy_pct: {min: 50}\n";
  const fs::path out = dir / "out";
  const std::string run = SemnavExe() + " run " + Quote(dir / "tiny.yaml") + " -o " + Quote(out);

  const ProcessResult first = RunCommand(run);
  INFO(first.out << first.err);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.out, Contains("steps 2 ran, 0 cached"));
  CHECK_THAT(first.out, Contains("seg_segnet_global_accuracy_pct"));
  const nlohmann::json metrics = nlohmann::json::parse(Slurp(out / "metrics.json"));
  const double accuracy = metrics["metrics"]["seg_segnet_global_accuracy_pct"].get<double>();
  CHECK(accuracy > 50.0);
  CHECK(accuracy <= 100.0);
  CHECK_THAT(Slurp(out / "report.md"), Contains("90.02"));
  CHECK_THAT(Slurp(out / "report.html"), Contains("<table>"));

  // The reruns skip the plots (a matplotlib start each); the steps are what they test.
  const ProcessResult second = RunCommand(run + " --set plots=false");
  CHECK(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("steps 0 ran, 2 cached, 0 failed, 0 skipped (0 processes)"));

  const ProcessResult gated = RunCommand(run + " --set plots=false --set gates.seg_segnet_global_accuracy_pct.min=99.99");
  CHECK(gated.exit_code == 1);
  CHECK_THAT(gated.out, Contains(">= 99.99"));
  CHECK_THAT(gated.out, Contains("FAIL"));

  const ProcessResult missing = RunCommand(run + " --set plots=false --set gates.gated_rms_m.max=1");
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.out, Contains("FAIL (missing)"));
}

TEST_CASE("semnav run: malformed experiment files are exit 2", "[experiments][cli]") {
  const fs::path dir = TempDir("run_cli_bad");
  const auto exit_code = [&](const std::string& text) {
    std::ofstream(dir / "bad.yaml") << text;
    const ProcessResult r = RunCommand(SemnavExe() + " run " + Quote(dir / "bad.yaml") + " -o " + Quote(dir / "out"));
    INFO(text << "\n" << r.err);
    CHECK_THAT(r.err, Contains("bad.yaml"));
    return r.exit_code;
  };
  CHECK(exit_code("name: x\nunknown_key: 3\n") == 2);
  CHECK(exit_code("gates: {x: {max: [1, 2]}}\n") == 2);
  const ProcessResult r = RunCommand(SemnavExe() + " run " + Quote(dir / "missing.yaml") + " -o " + Quote(dir / "o"));
  CHECK(r.exit_code == 2);
  const ProcessResult set = RunCommand(SemnavExe() + " sweep " + Quote(dir / "bad.yaml") + " -o " + Quote(dir / "o") +
                                       " --set gates.x.max=abc");
  CHECK(set.exit_code == 2);
}

}  // namespace semnav::test
