// `semnav nav --map` end to end: a bad map file is bad input (exit 2) named in the message,
// reported before the drive is read.

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "test/support/process.h"

namespace semnav {
namespace {

TEST_CASE("semnav nav --map: a file that is not a map exits 2 naming it", "[localization][cli]") {
  const std::filesystem::path dir = test::TempDir("nav_map_cli");
  const std::filesystem::path bad = dir / "garbage.sqlite";
  { std::ofstream(bad) << "this is not an SQLite database\n"; }
  const test::ProcessResult r = test::RunCommand(test::SemnavExe() + " nav " + (dir / "no_drive").string() +
                                                 " --map " + bad.string() + " -o " +
                                                 (dir / "run").string() + " --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("garbage.sqlite") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
  const test::ProcessResult missing = test::RunCommand(
      test::SemnavExe() + " nav " + (dir / "no_drive").string() + " --map " +
      (dir / "missing.sqlite").string() + " -o " + (dir / "run").string() + " --quiet");
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("missing.sqlite") != std::string::npos);
}

}  // namespace
}  // namespace semnav
