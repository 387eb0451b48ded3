#pragma once
// A stand-in for the semnav executable in runner tests: a /bin/sh script that logs each
// invocation (one line in $SEMNAV_STUB_LOG) and writes small, plausible outputs, so step
// caching, metrics, reports and gates are tested in milliseconds. Like the real CLI today,
// `map`, `nav --map` and `eval resection` exit 3 with "not implemented yet". A nav run's ATE
// is 2.0 m with --gate off and 1.5 m otherwise (drift 3 % / 2 %); `eval seg` reports 90.5 %;
// `eval features` 100 keypoints, 30 % on Road (without sun0: shadow_edge null).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>

#include <cstdlib>

#include "test/support/process.h"

namespace semnav::test {

inline const char* const kStubScript = R"SH(#!/bin/sh
echo "$*" >> "$SEMNAV_STUB_LOG"
while [ "$1" = "--quiet" ] || [ "$1" = "--threads" ]; do
  if [ "$1" = "--threads" ]; then shift; fi
  shift
done
cmd="$1"; shift
out=""; gate=""; map=""; first="$1"
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out="$2"; shift ;;
    --gate) gate="$2"; shift ;;
    --map) map="$2"; shift ;;
  esac
  shift
done
case "$cmd" in
  drive)
    [ -n "$SEMNAV_STUB_FAIL_DRIVE" ] && { echo "semnav: error: stub drive failure" >&2; exit 2; }
    mkdir -p "$out/mav0/cam0" && echo "drive of $first" > "$out/manifest.json"
    printf '#timestamp [ns],filename\n0,0.png\n50000000,50000000.png\n100000000,100000000.png\n' \
      > "$out/mav0/cam0/data.csv" ;;
  nav)
    if [ -n "$map" ]; then echo "semnav: internal error: 'nav --map' is not implemented yet" >&2; exit 3; fi
    mkdir -p "$out" && echo "$gate" > "$out/gate.txt" ;;
  map) echo "semnav: internal error: 'map' is not implemented yet" >&2; exit 3 ;;
  eval)
    if [ "$first" = "seg" ]; then
      echo '{"global_accuracy": 0.905, "class_average_accuracy": 0.70, "mean_iou": 0.6, "error_rate": 0.095}'
    elif [ "$first" = "features" ]; then
      echo '{"frames": 3, "keypoints": {"count": 100, "by_class": {"Road": {"count": 30, "share": 0.3}, "Building": {"count": 70, "share": 0.7}}}, "road_keypoints": {"count": 30, "shadow_edge": null, "marking": {"count": 3, "share": 0.1}, "surface": {"count": 24, "share": 0.8}, "other": {"count": 3, "share": 0.1}}}'
    elif [ "$first" = "resection" ]; then
      echo "semnav: internal error: 'eval resection' is not implemented yet" >&2; exit 3
    elif [ "$(cat "$first/gate.txt")" = "off" ]; then
      echo '{"ate_rmse_m": 2.0, "ate_median_m": 1.8, "ate_p90_m": 3.0, "drift_pct": 3.0, "final_error_m": 4.0, "gate": {"precision": 0.8, "recall": 1.0}}'
    else
      echo '{"ate_rmse_m": 1.5, "ate_median_m": 1.2, "ate_p90_m": 2.5, "drift_pct": 2.0, "final_error_m": 3.0, "gate": {"precision": 0.9, "recall": 0.95}}'
    fi ;;
  *) echo "semnav: error: stub does not know $cmd" >&2; exit 2 ;;
esac
)SH";

/// Writes the stub into `dir` and points $SEMNAV_STUB_LOG at dir/calls.log; returns its path.
inline std::filesystem::path WriteStubSemnav(const std::filesystem::path& dir) {
  const std::filesystem::path exe = dir / "stub_semnav.sh";
  std::ofstream(exe) << kStubScript;
  ::chmod(exe.c_str(), 0755);
  ::setenv("SEMNAV_STUB_LOG", (dir / "calls.log").c_str(), 1);
  return exe;
}

/// Lines of the stub's call log (one per process started).
inline int StubCalls(const std::filesystem::path& dir) {
  std::ifstream in(dir / "calls.log");
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace semnav::test
