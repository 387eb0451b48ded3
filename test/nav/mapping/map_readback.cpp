#include "test/nav/mapping/map_readback.h"

#include <algorithm>

#include <Eigen/Cholesky>

#include "nav/mapping/map_reader.h"

namespace semnav::test {

MapReadBack ReadBackMap(const std::filesystem::path& path) {
  const MapReader reader(path);
  const LandmarkMap map = reader.ReadAll();
  const MapStats stats = reader.Stats();
  MapReadBack r;
  r.num_landmarks = stats.num_landmarks;
  r.num_keyframes = stats.num_keyframes;
  r.num_observations = stats.num_observations;
  r.landmarks_per_class = stats.landmarks_per_class;
  r.gate_policy = reader.provenance().gate_policy;
  r.config_yaml = reader.provenance().config_yaml;
  for (const MapObservation& o : map.observations) {
    if (std::any_of(o.descriptor.begin(), o.descriptor.end(), [](std::uint8_t b) { return b != 0; })) {
      ++r.observations_with_descriptor;
    }
  }
  for (const MapLandmark& l : map.landmarks) {
    if (Eigen::LLT<Eigen::Matrix3d>(l.covariance_m2).info() == Eigen::Success) {
      ++r.landmarks_with_covariance;
    }
    r.max_landmark_error_px = std::max(r.max_landmark_error_px, l.mean_reprojection_error_px);
  }
  return r;
}

}  // namespace semnav::test
