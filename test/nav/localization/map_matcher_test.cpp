#include "nav/localization/map_matcher.h"

#include <vector>

#include <catch2/catch.hpp>

namespace semnav {
namespace {

LabelHistogram Counts(SemanticClass c, int n) {
  LabelHistogram h;
  for (int i = 0; i < n; ++i) h.Add(c);
  return h;
}

// One map landmark 10 m ahead of an identity-pose camera and one keypoint exactly at its
// projection with the stored descriptor: the match stands or falls on the semantic gate.
struct OneMatch {
  PinholeRadtan camera = PinholeRadtan::FromHorizontalFov(640, 480, 90.0);
  Rigid3d body_from_cam;  // identity: the body is the camera
  MapCandidate landmark;
  MatchFeature feature;

  explicit OneMatch(const LabelHistogram& landmark_counts) {
    landmark.id = 7;
    landmark.p_in_world = Eigen::Vector3d(0.5, -0.2, 10.0);
    landmark.cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
    landmark.label_counts = landmark_counts;
    landmark.semantic_class = SemanticClass::kBuilding;
    OrbDescriptor d{};
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(37 * i + 11);
    landmark.descriptors = {d};
    landmark.octaves = {0};
    feature.pixel = *camera.ProjectUnbounded(landmark.p_in_world);
    feature.descriptor = d;
  }

  MapMatchResult Run() const {
    GateOptions g = PaperGateOptions(GatePerspective::kNavigation);
    return MatchMapLandmarks({landmark}, {feature}, Rigid3d{}, body_from_cam, camera, 0.1, 0.002,
                             SemanticGate(g), MapMatchingOptions{});
  }
};

}  // namespace

TEST_CASE("MatchMapLandmarks: the observation's labels join the landmark's counts before the gate",
          "[localization][gate]") {
  SECTION("a young track's noisy labels do not reject a facade landmark") {
    OneMatch m(Counts(SemanticClass::kBuilding, 20));
    m.feature.has_track = true;
    m.feature.track_labels = Counts(SemanticClass::kSky, 2);
    const MapMatchResult r = m.Run();
    CHECK(r.matches.size() == 1);
    CHECK(r.stats.rejected_observation_class == 0);
  }
  SECTION("a long track on a car now in front of the facade rejects the match") {
    OneMatch m(Counts(SemanticClass::kBuilding, 5));
    m.feature.has_track = true;
    m.feature.track_labels = Counts(SemanticClass::kVehicle, 12);
    const MapMatchResult r = m.Run();
    CHECK(r.matches.empty());
    CHECK(r.stats.rejected_observation_class == 1);
  }
  SECTION("without a track the keypoint's one label is added") {
    OneMatch m(Counts(SemanticClass::kBuilding, 3));
    m.feature.label = SemanticClass::kVehicle;
    CHECK(m.Run().matches.size() == 1);
    // One Building, one Pole, one Fence: valid (a tie of valid classes); one Vehicle label
    // more ties an invalid class with them, and the mode gate rejects ties with an invalid class.
    LabelHistogram tie = Counts(SemanticClass::kBuilding, 1);
    tie.Merge(Counts(SemanticClass::kPole, 1));
    tie.Merge(Counts(SemanticClass::kFence, 1));
    OneMatch n(tie);
    n.feature.label = SemanticClass::kVehicle;
    const MapMatchResult r = n.Run();
    CHECK(r.matches.empty());
    CHECK(r.stats.rejected_observation_class == 1);
  }
  SECTION("a landmark whose own counts are invalid is rejected on the map side first") {
    OneMatch m(Counts(SemanticClass::kRoad, 10));
    m.feature.has_track = true;
    m.feature.track_labels = Counts(SemanticClass::kBuilding, 30);
    const MapMatchResult r = m.Run();
    CHECK(r.matches.empty());
    CHECK(r.stats.rejected_landmark_class == 1);
    CHECK(r.stats.rejected_observation_class == 0);
  }
}

}  // namespace semnav
