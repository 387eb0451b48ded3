// End to end: `semnav map info` (eval/cli/map_info_command.cpp) on a synthetic map and on
// bad files, and the `map` parent that is still a stub. Registered as its own ctest entry
// (nav/mapping/info_cli) because it needs the executable.

#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "nav/mapping/map_writer.h"
#include "test/nav/mapping/synthetic_map.h"
#include "test/support/process.h"

namespace semnav {
namespace {

using Catch::Matchers::Contains;

std::string Quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST_CASE("semnav map info --json: one object with the map's figures", "[cli]") {
  const auto path = test::TempDir("map_info") / "winter.sqlite";
  const LandmarkMap map = test::MakeSyntheticMap({.num_landmarks = 130});
  WriteLandmarkMap(path, map);
  const auto r = test::RunCommand(test::SemnavExe() + " map info " + Quote(path) + " --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);  // throws unless stdout is exactly one JSON value
  REQUIRE(j.is_object());
  CHECK(j["landmarks"] == 130);
  CHECK(j["keyframes"] == 40);
  CHECK(j["stored_observations"] == 130 * 5);
  std::int64_t sum = 0;
  for (const auto& [name, count] : j["landmarks_per_class"].items()) sum += count.get<std::int64_t>();
  CHECK(sum == 130);
  CHECK(j["landmarks_per_class"]["Building"] == 10);  // classes cycle every 13 landmarks
  CHECK(j["geo_reference"]["lat"].get<double>() == map.geo_reference.lat_deg);
  CHECK(j["gate_policy"] == "mode");
  CHECK(j["config_yaml"] == map.provenance.config_yaml);
  CHECK(j["file_size_bytes"].get<std::uintmax_t>() == std::filesystem::file_size(path));
  double max_x = -1e9;
  for (const MapLandmark& l : map.landmarks) max_x = std::max(max_x, l.position_in_world.x());
  CHECK(j["extent_m"]["max"][0].get<double>() == max_x);
}

TEST_CASE("semnav map info: text output names classes, geo-reference and config", "[cli]") {
  const auto path = test::TempDir("map_info_text") / "m.sqlite";
  WriteLandmarkMap(path, test::MakeSyntheticMap({.num_landmarks = 26}));
  const auto r = test::RunCommand(test::SemnavExe() + " map info " + Quote(path));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("landmarks    26"));
  CHECK_THAT(r.out, Contains("RoadMarking"));
  CHECK_THAT(r.out, Contains("lat 40.3486000"));
  CHECK_THAT(r.out, Contains("| gate:"));
  CHECK_THAT(r.out, Contains("keyframes    40"));
}

TEST_CASE("semnav map info: a bad file is one line and exit code 2", "[cli]") {
  const auto dir = test::TempDir("map_info_bad");
  {
    std::ofstream(dir / "text.sqlite") << "hello\n";
  }
  for (const auto& path : {dir / "text.sqlite", dir / "missing.sqlite"}) {
    const auto r = test::RunCommand(test::SemnavExe() + " map info " + Quote(path) + " --json");
    INFO(path);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Contains(path.filename().string()));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("semnav map: help works, a missing drive and info without a file are bad input", "[cli]") {
  auto r = test::RunCommand(test::SemnavExe() + " map --help");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("info"));
  r = test::RunCommand(test::SemnavExe() + " map info --help");
  CHECK(r.exit_code == 0);
  r = test::RunCommand(test::SemnavExe() + " map some/drive -o x.sqlite");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("some/drive"));
  r = test::RunCommand(test::SemnavExe() + " map info");
  CHECK(r.exit_code == 2);
}

}  // namespace
}  // namespace semnav
