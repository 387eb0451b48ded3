// Camera resection (eval/metrics/resection.h) on synthetic 2D-3D data: landmarks projected
// through a known pose with pixel noise, descriptors copied from the map with a few bits
// flipped, random distractors, and "moved parked cars": Vehicle landmarks whose map
// position is offset from where the test frame sees them, the outliers semantic selection
// is meant to remove (Murali et al. 2017 s IV-B).

#include "eval/metrics/resection.h"

#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/core.hpp>

#include "nav/core/random.h"
#include "test/support/matchers.h"

namespace semnav::eval {
namespace {

using Catch::Detail::Approx;

PinholeRadtan TestCamera() {
  PinholeRadtan c;
  c.width = 640;
  c.height = 480;
  c.fx = 460.0;
  c.fy = 455.0;
  c.cx = 321.0;
  c.cy = 238.5;
  c.k1 = -0.12;
  c.k2 = 0.02;
  c.p1 = 0.0005;
  c.p2 = -0.0004;
  return c;
}

// Camera looking north (world +y), x east, y down, 1.6 m above the ground, slightly yawed.
Rigid3d TruePose() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(0, 1, 0);
  const Eigen::Quaterniond q = ExpSO3(Eigen::Vector3d(0, 0, 0.2)) * Eigen::Quaterniond(R);
  return Rigid3d(q.normalized(), Eigen::Vector3d(12.0, -4.0, 1.6));
}

MapDescriptor RandomDescriptor(RandomSequence& r) {
  MapDescriptor d{};
  for (std::uint8_t& b : d) b = static_cast<std::uint8_t>(r.UniformInt(256));
  return d;
}

MapDescriptor FlipBits(MapDescriptor d, int bits, RandomSequence& r) {
  for (int k = 0; k < bits; ++k) {
    const std::uint64_t bit = r.UniformInt(256);
    d[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  return d;
}

struct SceneSpec {
  int num_static = 80;        // valid-class landmarks seen where the map has them
  int num_moved_cars = 0;     // Vehicle landmarks seen offset by car_shift_in_world
  Eigen::Vector3d car_shift_in_world{1.8, 0.6, 0.0};  // where the cars went [m]
  int num_distractors = 200;  // features with random descriptors (no map counterpart)
  int num_unseen = 100;       // map candidates not seen in the frame
  double pixel_sigma = 0.5;   // [px]
  int flipped_bits = 6;       // descriptor bits changed between map and frame
  bool label_cars_in_frame = true;  // predicted labels on the frame's car features
  std::uint64_t seed = 3;
};

struct Scene {
  std::vector<ResectionFeature> features;
  std::vector<ResectionCandidate> candidates;
  Rigid3d world_from_cam = TruePose();
  PinholeRadtan camera = TestCamera();
  int num_car_candidates = 0;
};

// A point in front of the camera at a random pixel and depth, in the world frame.
Eigen::Vector3d PointInView(const Scene& s, RandomSequence& r, double min_depth, double max_depth) {
  const Eigen::Vector2d pixel(r.Uniform(20.0, s.camera.width - 20.0),
                              r.Uniform(20.0, s.camera.height - 20.0));
  const Eigen::Vector3d ray = *s.camera.Unproject(pixel);
  return s.world_from_cam * (ray * r.Uniform(min_depth, max_depth));
}

Scene MakeScene(const SceneSpec& spec) {
  Scene s;
  const RandomStream stream(spec.seed, "test/resection");
  const Rigid3d cam_from_world = s.world_from_cam.Inverse();
  constexpr std::array<SemanticClass, 5> kStatic = {SemanticClass::kBuilding, SemanticClass::kTree,
                                                    SemanticClass::kPole, SemanticClass::kFence,
                                                    SemanticClass::kSignSymbol};
  std::int64_t next_id = 100;
  // Sees the landmark (seen_at_in_world may differ from its map position) as a feature.
  auto add_seen = [&](RandomSequence& r, const Eigen::Vector3d& map_position,
                      const Eigen::Vector3d& seen_at_in_world, SemanticClass map_class,
                      SemanticClass frame_label) {
    const auto pixel = s.camera.Project(cam_from_world * seen_at_in_world);
    if (!pixel) return;
    ResectionCandidate c;
    c.landmark_id = MapLandmarkId{next_id++};
    c.position_in_world = map_position;
    c.semantic_class = map_class;
    c.descriptor = RandomDescriptor(r);
    ResectionFeature f;
    f.pixel = *pixel + Eigen::Vector2d(r.Normal(0.0, spec.pixel_sigma), r.Normal(0.0, spec.pixel_sigma));
    f.descriptor = FlipBits(c.descriptor, spec.flipped_bits, r);
    f.label = frame_label;
    s.candidates.push_back(c);
    s.features.push_back(f);
  };
  for (int i = 0; i < spec.num_static; ++i) {
    RandomSequence r = stream.Child("static").At(static_cast<std::uint64_t>(i));
    const Eigen::Vector3d p = PointInView(s, r, 4.0, 40.0);
    const SemanticClass c = kStatic[static_cast<std::size_t>(i) % kStatic.size()];
    add_seen(r, p, p, c, c);
  }
  for (int i = 0; i < spec.num_moved_cars; ++i) {
    RandomSequence r = stream.Child("cars").At(static_cast<std::uint64_t>(i));
    const Eigen::Vector3d p = PointInView(s, r, 5.0, 15.0);
    const std::size_t before = s.candidates.size();
    add_seen(r, p, p + spec.car_shift_in_world, SemanticClass::kVehicle,
             spec.label_cars_in_frame ? SemanticClass::kVehicle : SemanticClass::kVoid);
    s.num_car_candidates += static_cast<int>(s.candidates.size() - before);
  }
  for (int i = 0; i < spec.num_distractors; ++i) {
    RandomSequence r = stream.Child("distractors").At(static_cast<std::uint64_t>(i));
    ResectionFeature f;
    f.pixel = Eigen::Vector2d(r.Uniform(0.0, 639.0), r.Uniform(0.0, 479.0));
    f.descriptor = RandomDescriptor(r);
    f.label = SemanticClass::kRoad;
    s.features.push_back(f);
  }
  for (int i = 0; i < spec.num_unseen; ++i) {
    RandomSequence r = stream.Child("unseen").At(static_cast<std::uint64_t>(i));
    ResectionCandidate c;
    c.landmark_id = MapLandmarkId{next_id++};
    c.position_in_world = PointInView(s, r, 4.0, 40.0);
    c.semantic_class = SemanticClass::kBuilding;
    c.descriptor = RandomDescriptor(r);
    s.candidates.push_back(c);
  }
  return s;
}

ClassMask MappingValid() {
  ClassMask valid{};
  for (SemanticClass c : {SemanticClass::kPole, SemanticClass::kRoadMarking, SemanticClass::kPavement,
                          SemanticClass::kSignSymbol, SemanticClass::kTree, SemanticClass::kBuilding,
                          SemanticClass::kFence}) {
    valid[LabelIndex(c)] = true;
  }
  return valid;
}

TEST_CASE("Resection: a clean frame gives the true pose through distortion and pixel noise",
          "[resection]") {
  const Scene s = MakeScene({});
  const ResectionOptions options;
  const FrameResection r = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
  // Every static landmark matched to its own feature, no distractor or unseen candidate.
  REQUIRE(r.matches.size() == 80);
  for (const DescriptorMatch& m : r.matches) {
    CHECK(m.feature == m.candidate);
    CHECK(m.distance <= 6);
  }
  REQUIRE(r.without_selection.solved());
  CHECK(r.without_selection.num_inliers >= 75);
  CHECK(r.without_selection.rms_reprojection_px < 1.5);
  CHECK_THAT(r.without_selection.world_from_cam, test::PoseNear(s.world_from_cam, 0.005, 0.08));
  CHECK(ResectionError(r.without_selection.world_from_cam, s.world_from_cam) < 0.08);
  // Nothing to remove: selection keeps every match and gives the same pose.
  CHECK(r.num_selected_matches == 80);
  REQUIRE(r.with_selection.solved());
  CHECK(r.with_selection.world_from_cam.translation == r.without_selection.world_from_cam.translation);
}

TEST_CASE("Resection: selection removes moved parked cars that RANSAC alone accepts",
          "[resection]") {
  // More car features than static ones, all moved by the same offset: without selection the
  // largest consensus is the cars', i.e. a camera displaced by the cars' shift.
  SceneSpec spec;
  spec.num_static = 40;
  spec.num_moved_cars = 90;
  const Scene s = MakeScene(spec);
  REQUIRE(s.num_car_candidates > 60);
  const ResectionOptions options;
  const FrameResection r = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
  REQUIRE(r.matches.size() == static_cast<std::size_t>(40 + s.num_car_candidates));
  CHECK(r.num_selected_matches == 40);
  REQUIRE(r.without_selection.solved());
  REQUIRE(r.with_selection.solved());
  const double without = ResectionError(r.without_selection.world_from_cam, s.world_from_cam);
  const double with = ResectionError(r.with_selection.world_from_cam, s.world_from_cam);
  CHECK(r.with_selection.num_matches < r.without_selection.num_matches);
  CHECK(with < 0.1);
  CHECK(without > 1.0);  // the cars moved 1.9 m
  CHECK(with < without);

  SECTION("the map class alone selects when the frame's labels are Void") {
    spec.label_cars_in_frame = false;
    const Scene v = MakeScene(spec);
    const FrameResection rv = ResectFrame(v.features, v.candidates, v.camera, MappingValid(), options);
    CHECK(rv.num_selected_matches == 40);
    REQUIRE(rv.with_selection.solved());
    CHECK(ResectionError(rv.with_selection.world_from_cam, v.world_from_cam) < 0.1);
  }
}

TEST_CASE("Resection: a few moved cars among many static landmarks are RANSAC outliers",
          "[resection]") {
  SceneSpec spec;
  spec.num_static = 100;
  spec.num_moved_cars = 25;
  const Scene s = MakeScene(spec);
  const FrameResection r =
      ResectFrame(s.features, s.candidates, s.camera, MappingValid(), ResectionOptions{});
  REQUIRE(r.without_selection.solved());
  REQUIRE(r.with_selection.solved());
  CHECK(r.num_selected_matches == 100);
  CHECK(r.without_selection.num_matches == 100 + s.num_car_candidates);
  CHECK(r.without_selection.num_inliers <= 100 + 2);  // the cars (1.9 m off) are rejected
  CHECK(ResectionError(r.without_selection.world_from_cam, s.world_from_cam) < 0.1);
  CHECK(ResectionError(r.with_selection.world_from_cam, s.world_from_cam) < 0.1);
}

TEST_CASE("Resection: too few matches or inconsistent matches are failures, not errors",
          "[resection]") {
  const ResectionOptions options;
  const PinholeRadtan camera = TestCamera();
  SECTION("nothing to match") {
    const FrameResection r = ResectFrame({}, {}, camera, MappingValid(), options);
    CHECK(r.matches.empty());
    CHECK(r.without_selection.status == ResectionStatus::kTooFewMatches);
    CHECK(r.with_selection.status == ResectionStatus::kTooFewMatches);
  }
  SECTION("five matches, one fewer than min_matches") {
    SceneSpec spec;
    spec.num_static = 5;
    const Scene s = MakeScene(spec);
    const FrameResection r = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
    CHECK(r.matches.size() == 5);
    CHECK(r.without_selection.status == ResectionStatus::kTooFewMatches);
    CHECK(r.without_selection.num_matches == 5);
    CHECK_FALSE(r.without_selection.message.empty());
  }
  SECTION("only cars: selection leaves nothing while all matches still solve") {
    SceneSpec spec;
    spec.num_static = 0;
    spec.num_moved_cars = 30;
    const Scene s = MakeScene(spec);
    const FrameResection r = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
    CHECK(r.num_selected_matches == 0);
    CHECK(r.with_selection.status == ResectionStatus::kTooFewMatches);
    CHECK(r.without_selection.solved());
  }
  SECTION("matches with random 3D points have no consensus") {
    const Scene s = MakeScene({.num_static = 60, .num_distractors = 0, .num_unseen = 0});
    std::vector<ResectionCandidate> shuffled = s.candidates;
    const RandomStream stream(11, "test/resection/random_points");
    for (std::size_t i = 0; i < shuffled.size(); ++i) {
      RandomSequence r = stream.At(i);
      shuffled[i].position_in_world = Eigen::Vector3d(r.Uniform(-50, 50), r.Uniform(-50, 50), r.Uniform(-5, 20));
    }
    const FrameResection r = ResectFrame(s.features, shuffled, s.camera, MappingValid(), options);
    CHECK(r.matches.size() == 60);
    CHECK_FALSE(r.without_selection.solved());
    CHECK(r.without_selection.num_inliers < options.min_inliers);
  }
}

TEST_CASE("Resection: the same inputs give bit-identical poses", "[resection]") {
  SceneSpec spec;
  spec.num_static = 50;
  spec.num_moved_cars = 20;
  const Scene s = MakeScene(spec);
  const ResectionOptions options;
  const FrameResection a = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
  // Disturb OpenCV's generator between the calls: the solve must reseed it.
  cv::theRNG().state = 12345;
  (void)cv::theRNG().next();
  const FrameResection b = ResectFrame(s.features, s.candidates, s.camera, MappingValid(), options);
  REQUIRE(a.without_selection.solved());
  CHECK(a.matches == b.matches);
  CHECK(a.without_selection.num_inliers == b.without_selection.num_inliers);
  CHECK(a.without_selection.world_from_cam.translation == b.without_selection.world_from_cam.translation);
  CHECK(a.without_selection.world_from_cam.rotation.coeffs() ==
        b.without_selection.world_from_cam.rotation.coeffs());
  CHECK(a.with_selection.world_from_cam.translation == b.with_selection.world_from_cam.translation);
}

TEST_CASE("MatchDescriptors: Hamming threshold, Lowe ratio and mutual best", "[resection]") {
  const RandomStream stream(5, "test/resection/match");
  RandomSequence r = stream.At(0);
  const MapDescriptor a = RandomDescriptor(r), b = RandomDescriptor(r);
  auto feature = [](const MapDescriptor& d) {
    ResectionFeature f;
    f.descriptor = d;
    return f;
  };
  auto candidate = [](const MapDescriptor& d) {
    ResectionCandidate c;
    c.descriptor = d;
    return c;
  };
  ResectionOptions options;
  SECTION("a close descriptor matches, a far one does not") {
    const MapDescriptor near = FlipBits(a, 10, r);
    const auto m = MatchDescriptors({feature(near), feature(b)}, {candidate(a)}, options);
    REQUIRE(m.size() == 1);
    CHECK(m[0].feature == 0);
    CHECK(m[0].candidate == 0);
    CHECK(m[0].distance == HammingDistance(near, a));
    options.max_hamming_distance = m[0].distance - 1;
    CHECK(MatchDescriptors({feature(near)}, {candidate(a)}, options).empty());
  }
  SECTION("two equally close candidates fail the ratio test") {
    const auto m = MatchDescriptors({feature(a)}, {candidate(FlipBits(a, 1, r)), candidate(a)}, options);
    // Distances 1 and 0: 0 < 0.8 * 1 passes; two at distance 0 do not.
    REQUIRE(m.size() == 1);
    CHECK(m[0].candidate == 1);
    const auto tie = MatchDescriptors({feature(a)}, {candidate(a), candidate(a)}, options);
    CHECK(tie.empty());
  }
  SECTION("mutual best: a candidate goes to its nearest feature only") {
    const MapDescriptor a3 = FlipBits(a, 3, r);
    const MapDescriptor a12 = FlipBits(a, 12, r);
    const auto m = MatchDescriptors({feature(a12), feature(a3)}, {candidate(a), candidate(b)}, options);
    REQUIRE(m.size() == 1);
    CHECK(m[0].feature == 1);
    options.mutual_best = false;
    // Without it the farther feature may match too, but a candidate is still used once.
    const auto m2 = MatchDescriptors({feature(a12), feature(a3)}, {candidate(a), candidate(b)}, options);
    REQUIRE(m2.size() == 1);
    CHECK(m2[0].feature == 0);
  }
}

TEST_CASE("SelectedBySemantics: map class must be valid, a frame label valid or Void",
          "[resection]") {
  const ClassMask valid = MappingValid();
  ResectionFeature f;
  ResectionCandidate c;
  c.semantic_class = SemanticClass::kBuilding;
  f.label = SemanticClass::kBuilding;
  CHECK(SelectedBySemantics(f, c, valid));
  f.label = SemanticClass::kVoid;
  CHECK(SelectedBySemantics(f, c, valid));
  f.label = SemanticClass::kVehicle;
  CHECK_FALSE(SelectedBySemantics(f, c, valid));
  f.label = SemanticClass::kTree;
  c.semantic_class = SemanticClass::kRoad;  // rejected by the mapping gate
  CHECK_FALSE(SelectedBySemantics(f, c, valid));
  c.semantic_class = SemanticClass::kVoid;
  CHECK_FALSE(SelectedBySemantics(f, c, valid));
}

TEST_CASE("NearestKeyframe: within distance and viewing angle, nearest first", "[resection]") {
  const Rigid3d pose = TruePose();
  auto keyframe = [](std::int64_t id, const Rigid3d& p) {
    MapKeyframe k;
    k.id = KeyframeId{id};
    k.world_from_cam = p;
    return k;
  };
  const Eigen::Vector3d ahead = pose.rotation * Eigen::Vector3d::UnitZ();
  std::vector<MapKeyframe> keyframes = {
      keyframe(1, Rigid3d(pose.rotation, pose.translation + 8.0 * ahead)),
      // Closer but looking sideways (60 deg about the camera's y axis).
      keyframe(2, Rigid3d(pose.rotation * ExpSO3(Eigen::Vector3d(0, M_PI / 3, 0)),
                          pose.translation + 1.0 * ahead)),
      keyframe(3, Rigid3d(pose.rotation * ExpSO3(Eigen::Vector3d(0, M_PI / 6, 0)),
                          pose.translation - 3.0 * ahead)),
      keyframe(4, Rigid3d(pose.rotation, pose.translation + 12.0 * ahead)),
  };
  const ResectionOptions options;
  REQUIRE(NearestKeyframe(keyframes, pose, options) == std::optional<std::size_t>(2));
  keyframes.erase(keyframes.begin() + 2);
  CHECK(NearestKeyframe(keyframes, pose, options) == std::optional<std::size_t>(0));
  keyframes.erase(keyframes.begin());
  CHECK_FALSE(NearestKeyframe(keyframes, pose, options).has_value());  // 1 m but 60 deg; 12 m
  CHECK_FALSE(NearestKeyframe({}, pose, options).has_value());
}

TEST_CASE("SummarizeResection: failures are counted, not averaged", "[resection]") {
  const Rigid3d truth = TruePose();
  std::vector<ResectionResult> results(4);
  std::vector<Rigid3d> truths(4, truth);
  for (int i = 0; i < 3; ++i) {
    results[i].status = ResectionStatus::kSolved;
    results[i].num_matches = 20;
    results[i].num_inliers = 10 + i;
    results[i].world_from_cam = Rigid3d(truth.rotation, truth.translation + Eigen::Vector3d(0, 0, i + 1.0));
  }
  results[3].status = ResectionStatus::kTooFewInliers;
  results[3].num_matches = 8;
  const ResectionSummary s = SummarizeResection(results, truths);
  CHECK(s.tried == 4);
  CHECK(s.solved == 3);
  CHECK(s.failed == 1);
  CHECK(s.failures_by_status[static_cast<int>(ResectionStatus::kTooFewInliers)] == 1);
  CHECK(s.error_m.count == 3);
  CHECK(s.error_m.mean == Approx(2.0));
  CHECK(s.error_m.std == Approx(std::sqrt(2.0 / 3.0)));
  CHECK(s.error_m.max == Approx(3.0));
  CHECK(s.mean_inliers == Approx(11.0));
  CHECK(s.mean_matches == Approx(17.0));
  CHECK_THROWS_AS(SummarizeResection(results, {}), InternalError);
}

TEST_CASE("ResectionOptions: out-of-range fields are InputErrors", "[resection]") {
  ResectionOptions o;
  CHECK_NOTHROW(o.Validate());
  o.ratio = 1.5;
  CHECK_THROWS_AS(o.Validate(), InputError);
  o = {};
  o.min_inliers = 3;
  CHECK_THROWS_AS(o.Validate(), InputError);
  o = {};
  o.max_keyframe_distance_m = 0.0;
  CHECK_THROWS_AS(o.Validate(), InputError);
}

TEST_CASE("ExtractResectionFeatures: each feature carries the label at its pixel", "[resection]") {
  // A random-block texture: plenty of corners; labels Building left, Vehicle right, Void top.
  Image8 image(320, 240);
  const RandomStream stream(9, "test/resection/texture");
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      RandomSequence r = stream.At(static_cast<std::uint64_t>(x / 6), static_cast<std::uint64_t>(y / 6));
      image(x, y) = static_cast<std::uint8_t>(r.UniformInt(256));
    }
  }
  Image8 labels(320, 240);
  for (int y = 0; y < labels.height; ++y) {
    for (int x = 0; x < labels.width; ++x) {
      labels(x, y) = y < 60 ? 255 : (x < 160 ? LabelIndex(SemanticClass::kBuilding)
                                             : LabelIndex(SemanticClass::kVehicle));
    }
  }
  OrbExtractorOptions orb;
  orb.num_features = 300;
  const OrbExtractor extractor(orb);
  const auto features = ExtractResectionFeatures(extractor, image, &labels);
  REQUIRE(features.size() > 100);
  int checked = 0;
  for (const ResectionFeature& f : features) {
    const int x = static_cast<int>(std::lround(f.pixel.x()));
    const int y = static_cast<int>(std::lround(f.pixel.y()));
    const SemanticClass expected =
        y < 60 ? SemanticClass::kVoid : (x < 160 ? SemanticClass::kBuilding : SemanticClass::kVehicle);
    CHECK(f.label == expected);
    ++checked;
  }
  CHECK(checked == static_cast<int>(features.size()));
  for (const ResectionFeature& f : ExtractResectionFeatures(extractor, image, nullptr)) {
    CHECK(f.label == SemanticClass::kVoid);
  }
  const Image8 small(10, 10);
  CHECK_THROWS_AS(ExtractResectionFeatures(extractor, image, &small), InternalError);
}

}  // namespace
}  // namespace semnav::eval
