#pragma once
// What map_builder_test checks in a written map file, read back with MapReader in its own
// translation unit (map_readback.cpp): nav/mapping/landmark_map.h and the estimator's headers
// both declare semnav::LandmarkId, so the builder test cannot include the reader directly.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace semnav::test {

struct MapReadBack {
  std::int64_t num_landmarks = 0;
  std::int64_t num_keyframes = 0;
  std::int64_t num_observations = 0;
  std::int64_t observations_with_descriptor = 0;  // descriptor not all zero
  std::int64_t landmarks_with_covariance = 0;     // positive definite covariance
  std::map<std::string, std::int64_t> landmarks_per_class;
  std::string gate_policy;
  std::string config_yaml;
  double max_landmark_error_px = 0.0;  // largest stored mean reprojection error
};

/// Reads `path` with MapReader (InputError as MapReader does).
MapReadBack ReadBackMap(const std::filesystem::path& path);

}  // namespace semnav::test
