// MapReader queries against brute force over the in-memory map: spheres, boxes, camera
// frusta, observations per landmark and keyframe, keyframe iteration, and Stats().

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "nav/core/random.h"
#include "nav/mapping/map_reader.h"
#include "nav/mapping/map_writer.h"
#include "test/nav/mapping/synthetic_map.h"
#include "test/support/process.h"

namespace semnav {
namespace {

std::vector<std::int64_t> Ids(const std::vector<MapLandmark>& landmarks) {
  std::vector<std::int64_t> ids;
  for (const MapLandmark& l : landmarks) ids.push_back(l.id.value);
  return ids;
}

template <typename Pred>
std::vector<std::int64_t> BruteForce(const LandmarkMap& map, Pred pred) {
  std::vector<std::int64_t> ids;
  for (const MapLandmark& l : map.landmarks) {
    if (pred(l)) ids.push_back(l.id.value);
  }
  return ids;  // map.landmarks is sorted by id
}

struct Fixture {
  Fixture() : map(test::MakeSyntheticMap({.num_landmarks = 600})) {
    path = test::TempDir("map_query") / "map.sqlite";
    WriteLandmarkMap(path, map);
  }
  LandmarkMap map;
  std::filesystem::path path;
};

TEST_CASE("MapReader: LandmarksNear and LandmarksInBox equal brute force", "[mapping]") {
  const Fixture f;
  const MapReader reader(f.path);
  const RandomStream random(3, "test/map_query");
  int non_empty = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomSequence r = random.At(static_cast<std::uint64_t>(trial));
    const Eigen::Vector3d c(r.Uniform(-220, 220), r.Uniform(-140, 140), r.Uniform(-5, 30));
    const double radius = r.Uniform(0.0, 80.0);
    const auto near = reader.LandmarksNear(c, radius);
    const auto expected = BruteForce(f.map, [&](const MapLandmark& l) {
      return (l.position_in_world - c).norm() <= radius;
    });
    INFO("trial " << trial);
    CHECK(Ids(near) == expected);
    non_empty += !expected.empty();

    const Eigen::Vector3d half(r.Uniform(0, 60), r.Uniform(0, 60), r.Uniform(0, 10));
    const auto in_box = reader.LandmarksInBox(c - half, c + half);
    CHECK(Ids(in_box) == BruteForce(f.map, [&](const MapLandmark& l) {
            return ((l.position_in_world - c).array().abs() <= half.array()).all();
          }));
  }
  CHECK(non_empty > 30);  // the trials exercise the refinement, not only empty results
  // Returned landmarks are the full records.
  const auto all = reader.LandmarksNear(Eigen::Vector3d::Zero(), 1e4);
  REQUIRE(all.size() == f.map.landmarks.size());
  CHECK(all == f.map.landmarks);
}

TEST_CASE("MapReader: a landmark exactly on the sphere or box boundary is included", "[mapping]") {
  const Fixture f;
  const MapReader reader(f.path);
  const MapLandmark& l = f.map.landmarks[17];
  const Eigen::Vector3d c = l.position_in_world + Eigen::Vector3d(3.0, 0.0, 0.0);
  const auto ids = Ids(reader.LandmarksNear(c, (l.position_in_world - c).norm()));
  CHECK(std::count(ids.begin(), ids.end(), l.id.value) == 1);
  const auto box = Ids(reader.LandmarksInBox(l.position_in_world, l.position_in_world));
  CHECK(std::count(box.begin(), box.end(), l.id.value) == 1);
  CHECK(reader.LandmarksNear(Eigen::Vector3d(5000, 0, 0), 10.0).empty());
}

TEST_CASE("MapReader: LandmarksInFrustum equals projecting every landmark", "[mapping]") {
  const Fixture f;
  const MapReader reader(f.path);
  PinholeRadtan camera = PinholeRadtan::FromHorizontalFov(640, 480, 70.0);
  const RandomStream random(5, "test/map_frustum");
  int total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RandomSequence r = random.At(static_cast<std::uint64_t>(trial));
    // Distortion on half the trials (barrel and pincushion).
    camera.k1 = trial % 2 ? r.Uniform(-0.3, 0.2) : 0.0;
    camera.k2 = trial % 2 ? r.Uniform(-0.05, 0.05) : 0.0;
    camera.p1 = trial % 2 ? r.Uniform(-0.002, 0.002) : 0.0;
    Rigid3d world_from_cam;
    world_from_cam.translation = {r.Uniform(-150, 150), r.Uniform(-100, 100), r.Uniform(0, 5)};
    world_from_cam.rotation =
        ExpSO3(Eigen::Vector3d(r.Uniform(-3.2, 3.2), r.Uniform(-3.2, 3.2), r.Uniform(-3.2, 3.2)));
    const double max_depth = r.Uniform(10.0, 150.0);
    const Rigid3d cam_from_world = world_from_cam.Inverse();
    const auto expected = BruteForce(f.map, [&](const MapLandmark& l) {
      const Eigen::Vector3d p = cam_from_world * l.position_in_world;
      return p.z() <= max_depth && camera.Project(p).has_value();
    });
    INFO("trial " << trial);
    CHECK(Ids(reader.LandmarksInFrustum(world_from_cam, camera, max_depth)) == expected);
    total += static_cast<int>(expected.size());
  }
  CHECK(total > 100);
}

TEST_CASE("MapReader: observations per landmark and per keyframe, keyframe lookups",
          "[mapping]") {
  const Fixture f;
  const MapReader reader(f.path);
  std::map<std::int64_t, std::vector<MapObservation>> by_landmark, by_keyframe;
  for (const MapObservation& o : f.map.observations) {
    by_landmark[o.landmark_id.value].push_back(o);
    by_keyframe[o.keyframe_id.value].push_back(o);
  }
  for (const MapLandmark& l : f.map.landmarks) {
    auto expected = by_landmark[l.id.value];
    std::sort(expected.begin(), expected.end(),
              [](const auto& a, const auto& b) { return a.keyframe_id < b.keyframe_id; });
    CHECK(reader.ObservationsOf(l.id) == expected);
    REQUIRE(reader.Landmark(l.id).has_value());
    CHECK(*reader.Landmark(l.id) == l);
  }
  for (const MapKeyframe& k : f.map.keyframes) {
    CHECK(reader.ObservationsIn(k.id) == by_keyframe[k.id.value]);  // by landmark id
    REQUIRE(reader.Keyframe(k.id).has_value());
    CHECK(*reader.Keyframe(k.id) == k);
  }
  CHECK_FALSE(reader.Landmark(MapLandmarkId{1001}).has_value());
  CHECK_FALSE(reader.Keyframe(KeyframeId{11}).has_value());
  CHECK(reader.ObservationsOf(MapLandmarkId{1001}).empty());
  std::vector<MapKeyframe> visited;
  reader.ForEachKeyframe([&](const MapKeyframe& k) { visited.push_back(k); });
  CHECK(visited == f.map.keyframes);
  CHECK(reader.Keyframes() == f.map.keyframes);
}

TEST_CASE("MapReader: Stats equal the figures computed from the map", "[mapping]") {
  const Fixture f;
  const MapReader reader(f.path);
  const MapStats s = reader.Stats();
  CHECK(s.num_landmarks == 600);
  CHECK(s.num_keyframes == 40);
  CHECK(s.num_observations == 600 * 5);
  std::map<std::string, std::int64_t> per_class;
  Eigen::AlignedBox3d extent;
  double obs = 0, reproj = 0;
  for (const MapLandmark& l : f.map.landmarks) {
    ++per_class[std::string(Name(l.semantic_class))];
    extent.extend(l.position_in_world);
    obs += l.num_observations;
    reproj += l.mean_reprojection_error_px;
  }
  CHECK(s.landmarks_per_class == per_class);
  CHECK(s.landmarks_per_class.size() == 13);  // 12 classes and Void
  CHECK(s.extent_in_world.min() == extent.min());
  CHECK(s.extent_in_world.max() == extent.max());
  CHECK(s.mean_observations_per_landmark == Approx(obs / 600).epsilon(1e-12));
  CHECK(s.mean_stored_observations_per_landmark == 5.0);
  CHECK(s.mean_reprojection_error_px == Approx(reproj / 600).epsilon(1e-12));
  CHECK(s.first_keyframe_t_ns == f.map.keyframes.front().t_ns);
  CHECK(s.last_keyframe_t_ns == f.map.keyframes.back().t_ns);
  CHECK(s.file_size_bytes == std::filesystem::file_size(f.path));
}

TEST_CASE("MapReader: movable, several readers on one file", "[mapping]") {
  const Fixture f;
  MapReader a(f.path);
  MapReader b(f.path);
  MapReader moved = std::move(a);
  CHECK(moved.NumLandmarks() == b.NumLandmarks());
  CHECK(moved.path() == f.path);
}

}  // namespace
}  // namespace semnav
