#pragma once
// A synthetic landmark map for the storage tests: landmarks of every class (and Void) spread
// over a town-sized ENU box, keyframes along a line, and each landmark observed in a run of
// consecutive keyframes with random pixels and descriptors. Keyed random streams only, so the
// same arguments give the same map.

#include <algorithm>
#include <cstdint>

#include "nav/core/geometry.h"
#include "nav/core/random.h"
#include "nav/mapping/landmark_map.h"

namespace semnav::test {

struct SyntheticMapSpec {
  std::uint64_t seed = 7;
  int num_landmarks = 300;
  int num_keyframes = 40;
  int observations_per_landmark = 5;  // <= num_keyframes
};

/// Ids are sparse (1000 + 3 i for landmarks, 10 + 2 i for keyframes) and the vectors are
/// sorted by id, as MapReader::ReadAll returns them.
inline LandmarkMap MakeSyntheticMap(const SyntheticMapSpec& spec = {}) {
  const RandomStream random(spec.seed, "test/synthetic_map");
  const RandomStream kf_stream = random.Child("keyframes");
  const RandomStream lm_stream = random.Child("landmarks");
  const RandomStream obs_stream = random.Child("observations");
  LandmarkMap map;
  map.geo_reference = {40.3486, -74.6594, 30.0};
  map.provenance.source_drive = "out/drives/winter_morning";
  map.provenance.config_yaml = "gate:\n  policy: mode\nmapping:\n  keyframe_every: 5\n";
  map.provenance.semnav_version = "semnav 0.1.0-test";
  map.provenance.gate_policy = "mode";
  map.provenance.created_by = "test/nav/mapping";
  map.provenance.extra["note"] = "synthetic";

  for (int i = 0; i < spec.num_keyframes; ++i) {
    RandomSequence r = kf_stream.At(static_cast<std::uint64_t>(i));
    MapKeyframe k;
    k.id = KeyframeId{10 + 2 * i};
    k.t_ns = 1'000'000'000LL + 250'000'000LL * i;
    k.world_from_cam.translation = {-150.0 + 7.5 * i, r.Uniform(-3.0, 3.0), 1.5};
    k.world_from_cam.rotation =
        ExpSO3(Eigen::Vector3d(r.Normal(0.0, 0.3), r.Normal(0.0, 0.3), r.Normal(0.0, 0.3)))
            .normalized();
    map.keyframes.push_back(k);
  }
  for (int i = 0; i < spec.num_landmarks; ++i) {
    RandomSequence r = lm_stream.At(static_cast<std::uint64_t>(i));
    MapLandmark l;
    l.id = MapLandmarkId{1000 + 3 * i};
    l.position_in_world = {r.Uniform(-200.0, 200.0), r.Uniform(-120.0, 120.0),
                           r.Uniform(-1.0, 25.0)};
    Eigen::Matrix3d a;
    for (int k = 0; k < 9; ++k) a(k / 3, k % 3) = r.Normal(0.0, 0.1);
    const Eigen::Matrix3d m = a * a.transpose();
    l.covariance_m2 = 0.5 * (m + m.transpose());
    l.semantic_class = (i % 13 == 12) ? SemanticClass::kVoid : kAllSemanticClasses[i % 13];
    for (int& c : l.label_counts.counts) c = static_cast<int>(r.UniformInt(4));
    l.label_counts.void_count = static_cast<int>(r.UniformInt(3));
    l.num_observations = spec.observations_per_landmark + static_cast<int>(r.UniformInt(20));
    l.mean_reprojection_error_px = r.Uniform(0.1, 2.0);
    l.triangulation_angle_deg = r.Uniform(0.5, 40.0);
    map.landmarks.push_back(l);

    const int first = static_cast<int>(
        r.UniformInt(static_cast<std::uint64_t>(spec.num_keyframes - spec.observations_per_landmark + 1)));
    for (int j = 0; j < spec.observations_per_landmark; ++j) {
      RandomSequence o_r = obs_stream.At(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j));
      MapObservation o;
      o.landmark_id = l.id;
      o.keyframe_id = map.keyframes[static_cast<std::size_t>(first + j)].id;
      o.pixel = {o_r.Uniform(-0.5, 639.5), o_r.Uniform(-0.5, 479.5)};
      o.octave = static_cast<int>(o_r.UniformInt(8));
      o.size_px = 31.0 * (1.0 + 0.2 * o.octave);
      o.angle_deg = o_r.Uniform(0.0, 360.0);
      const std::uint64_t label = o_r.UniformInt(13);
      o.label = label == 12 ? SemanticClass::kVoid : kAllSemanticClasses[label];
      for (std::uint8_t& b : o.descriptor) b = static_cast<std::uint8_t>(o_r.UniformInt(256));
      map.observations.push_back(o);
    }
  }
  return map;
}

}  // namespace semnav::test
