#include "nav/tracking/feature_tracker.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "nav/semantic/gate_ledger.h"
#include "test/nav/tracking/synthetic_sequence.h"

namespace semnav {
namespace {

constexpr std::int64_t kFrameNs = 50'000'000;  // 20 Hz

double Median(std::vector<double> v) {
  REQUIRE(!v.empty());
  const auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double Quantile(std::vector<double> v, double q) {
  REQUIRE(!v.empty());
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

CameraFrame Frame(int k, Image8 image) {
  CameraFrame f;
  f.t_ns = 1'000'000'000 + k * kFrameNs;
  f.image = std::move(image);
  return f;
}

// Birth record of each track: frame and the canvas point (camera-0 pixel) it started on.
struct Birth {
  int frame = 0;
  Eigen::Vector2d canvas;
};

// Tracks a plane sequence and returns the per-frame results; fills `births`.
std::vector<TrackingResult> RunPlane(const test::PlaneSequence& scene, int num_frames,
                                     const std::vector<Rigid3d>& poses, const TrackerOptions& options,
                                     std::map<std::int64_t, Birth>* births = nullptr,
                                     bool rotation_prior = false) {
  FeatureTracker tracker(scene.camera, options);
  std::vector<TrackingResult> results;
  for (int k = 0; k < num_frames; ++k) {
    std::optional<Eigen::Quaterniond> prior;
    if (rotation_prior && k > 0) prior = poses[k].rotation * poses[k - 1].rotation.inverse();
    results.push_back(tracker.Process(Frame(k, scene.Render(k, poses[k])), prior));
    if (births) {
      const Eigen::Matrix3d canvas_from_image = scene.ImageFromCanvas(poses[k]).inverse();
      for (const FeatureObservation& o : results.back().observations) {
        if (o.is_new) {
          Eigen::Vector2d c = test::ApplyHomography(canvas_from_image, o.pixel);
          (*births)[o.track_id.value] = {k, c};
        }
      }
    }
  }
  return results;
}

std::vector<Rigid3d> Poses(int n, const Eigen::Vector3d& w, const Eigen::Vector3d& v) {
  std::vector<Rigid3d> poses;
  for (int k = 0; k < n; ++k) poses.push_back(test::ConstantMotion(k, w, v));
  return poses;
}

TEST_CASE("FeatureTracker: KLT tracks follow the true warp of a textured plane to sub-pixel",
          "[tracking][klt]") {
  test::PlaneSequence scene = test::MakePlaneSequence(11);
  scene.plane_normal = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  constexpr int kFrames = 10;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d(0.0, 0.003, 0.002), Eigen::Vector3d(0.04, 0.01, 0.1));
  std::map<std::int64_t, Birth> births;
  TrackerOptions options;
  options.detection.min_live_fraction = 1.0;  // refill every frame: many tracks of every age
  const std::vector<TrackingResult> results = RunPlane(scene, kFrames, poses, options, &births);
  std::vector<double> errors;
  for (int k = 1; k < kFrames; ++k) {
    const Eigen::Matrix3d image_from_canvas = scene.ImageFromCanvas(poses[k]);
    for (const FeatureObservation& o : results[k].observations) {
      if (o.is_new) continue;
      const Eigen::Vector2d truth = test::ApplyHomography(image_from_canvas, births.at(o.track_id.value).canvas);
      errors.push_back((o.pixel - truth).norm());
    }
    CHECK(results[k].status == TrackingStatus::kOk);
  }
  const double median = Median(errors), p95 = Quantile(errors, 0.95);
  INFO("median " << median << " px, p95 " << p95 << " px over " << errors.size() << " observations");
  CHECK(results[0].observations.size() >= 600);
  CHECK(results.back().num_tracked >= 600);
  CHECK(median < 0.3);
  CHECK(p95 < 1.0);
}

TEST_CASE("FeatureTracker: the forward-backward check removes tracks through injected noise",
          "[tracking][klt]") {
  test::PlaneSequence scene = test::MakePlaneSequence(12);
  scene.noise_texture = test::MakeTexture(640 + 2 * scene.margin_px, 480 + 2 * scene.margin_px,
                                          99, "test/noise", 3.0);
  const RandomStream stream(13, "test/noise_patches");
  for (int k = 0; k < 60; ++k) {
    RandomSequence r = stream.At(k);
    const Eigen::Vector2d c(r.Uniform(40, 600), r.Uniform(40, 440));
    scene.noise_patches.push_back({1, Eigen::AlignedBox2d(c.array() - 14.0, c.array() + 14.0)});
  }
  const std::vector<Rigid3d> poses =
      Poses(2, Eigen::Vector3d(0.0, 0.0, 0.001), Eigen::Vector3d(0.05, 0.02, 0.0));
  const auto run = [&](double max_fb_px, int* off, int* in_patches_survived) {
    TrackerOptions options;
    options.rejection.enabled = false;  // isolate the flow check
    options.klt.max_forward_backward_px = max_fb_px;
    std::map<std::int64_t, Birth> births;
    const std::vector<TrackingResult> results = RunPlane(scene, 2, poses, options, &births);
    const Eigen::Matrix3d image_from_canvas = scene.ImageFromCanvas(poses[1]);
    *off = 0;
    *in_patches_survived = 0;
    for (const FeatureObservation& o : results[1].observations) {
      if (o.is_new) continue;
      const Eigen::Vector2d canvas = births.at(o.track_id.value).canvas;
      *off += (o.pixel - test::ApplyHomography(image_from_canvas, canvas)).norm() > 1.0;
      for (const auto& patch : scene.noise_patches) *in_patches_survived += patch.second.contains(canvas);
    }
    return results[1];
  };
  int off_checked = 0, off_unchecked = 0, in_checked = 0, in_unchecked = 0;
  const TrackingResult checked = run(0.5, &off_checked, &in_checked);
  const TrackingResult unchecked = run(1e6, &off_unchecked, &in_unchecked);
  INFO("off by > 1 px: " << off_checked << " with the check, " << off_unchecked << " without; "
       "tracks from noise patches surviving: " << in_checked << " / " << in_unchecked);
  CHECK(off_unchecked >= 30);
  CHECK(off_checked * 5 <= off_unchecked);
  CHECK(checked.num_flow_failed > unchecked.num_flow_failed);
  CHECK(in_checked * 3 < in_unchecked);
}

TEST_CASE("FeatureTracker: RANSAC rejects features on an independently moving patch",
          "[tracking][ransac]") {
  // Two depths (8 m left of x = 320, 16 m right of it): a non-planar static scene, so the
  // essential matrix is unique (a single plane admits two).
  test::PlaneSequence scene = test::MakePlaneSequence(14);
  scene.plane_distance_m = 8.0;
  scene.has_second_plane = true;
  scene.second_plane_distance_m = 16.0;
  scene.has_car = true;
  scene.car_box = Eigen::AlignedBox2d(Eigen::Vector2d(80, 150), Eigen::Vector2d(260, 300));
  scene.car_velocity_px = Eigen::Vector2d(0.0, 3.0);
  scene.car_texture = test::MakeTexture(180, 150, 15, "test/car");
  constexpr int kFrames = 6;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.05, 0.0, 0.0));
  const auto run = [&](bool rejection, bool rotation_prior, int* car_total, int* car_alive,
                       int* static_total, int* static_alive) {
    TrackerOptions options;
    options.rejection.enabled = rejection;
    std::map<std::int64_t, Birth> births;
    const std::vector<TrackingResult> results =
        RunPlane(scene, kFrames, poses, options, &births, rotation_prior);
    std::set<std::int64_t> alive;
    for (const FeatureObservation& o : results.back().observations) alive.insert(o.track_id.value);
    Eigen::AlignedBox2d inner = scene.car_box, outer = scene.car_box;
    inner.min().array() += 12.0;
    inner.max().array() -= 12.0;
    outer.min().array() -= 12.0;
    outer.max().array() += 12.0;
    outer.max().y() += kFrames * 3.0;
    *car_total = *car_alive = *static_total = *static_alive = 0;
    for (const auto& [id, birth] : births) {
      if (birth.frame != 0) continue;
      const bool is_alive = alive.count(id) > 0;
      if (inner.contains(birth.canvas)) {
        ++*car_total;
        *car_alive += is_alive;
      } else if (!outer.contains(birth.canvas) && birth.canvas.x() > 40 &&
                 std::abs(birth.canvas.x() - scene.split_x) > 30) {
        ++*static_total;  // (not near the left edge, which leaves the view, or the depth step)
        *static_alive += is_alive;
      }
    }
    return results;
  };
  int car_total, car_alive, static_total, static_alive;
  const auto with = run(true, false, &car_total, &car_alive, &static_total, &static_alive);
  INFO("essential RANSAC: car " << car_alive << "/" << car_total << " alive, static "
                                << static_alive << "/" << static_total);
  CHECK(car_total >= 30);
  CHECK(car_alive * 10 <= car_total);
  CHECK(static_alive >= 0.95 * static_total);
  int rejected = 0;
  for (const TrackingResult& r : with) rejected += r.num_rejected;
  CHECK(rejected >= car_total - car_alive - 5);

  int car_total2, car_alive2, static_total2, static_alive2;
  run(true, true, &car_total2, &car_alive2, &static_total2, &static_alive2);
  INFO("rotation prior: car " << car_alive2 << "/" << car_total2 << " alive, static "
                              << static_alive2 << "/" << static_total2);
  CHECK(car_alive2 * 10 <= car_total2);
  CHECK(static_alive2 >= 0.95 * static_total2);

  int car_total3, car_alive3, static_total3, static_alive3;
  run(false, false, &car_total3, &car_alive3, &static_total3, &static_alive3);
  INFO("no rejection: car " << car_alive3 << "/" << car_total3 << " alive");
  CHECK(car_alive3 >= 0.8 * car_total3);
}

TEST_CASE("FeatureTracker: label histograms count the labels of the given label images",
          "[tracking][labels]") {
  test::PlaneSequence scene = test::MakePlaneSequence(16);
  constexpr int kFrames = 9;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.06, 0.03, 0.0));
  // Labels in image coordinates: Building left of x = 320, Tree right of it, Void in the top
  // 60 rows, and every fourth frame all Sky (a segmentation that flickers).
  const auto label_at = [](int k, int x, int y) -> std::uint8_t {
    if (y < 60) return 255;
    if (k % 4 == 3) return LabelIndex(SemanticClass::kSky);
    return x < 320 ? LabelIndex(SemanticClass::kBuilding) : LabelIndex(SemanticClass::kTree);
  };
  FeatureTracker tracker(scene.camera, TrackerOptions{});
  std::map<std::int64_t, LabelHistogram> expected;
  int checked = 0;
  std::set<SemanticClass> seen;
  for (int k = 0; k < kFrames; ++k) {
    CameraFrame frame = Frame(k, scene.Render(k, poses[k]));
    Image8 labels(640, 480);
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) labels(x, y) = label_at(k, x, y);
    }
    frame.labels = labels;
    const TrackingResult r = tracker.Process(frame);
    for (const FeatureObservation& o : r.observations) {
      const int x = static_cast<int>(std::lround(o.pixel.x())), y = static_cast<int>(std::lround(o.pixel.y()));
      const std::uint8_t truth = label_at(k, x, y);
      CHECK(o.label == SemanticClassFromIndex(truth).value());
      seen.insert(o.label);
      if (o.is_new) expected.erase(o.track_id.value);
      expected[o.track_id.value].AddLabelIndex(truth);
      CHECK(o.label_counts == expected[o.track_id.value]);
      CHECK(o.label_counts.NumObservations() == o.track_length);
      ++checked;
    }
    for (const EndedTrack& e : r.ended) CHECK(e.label_counts == expected.at(e.track_id.value));
  }
  CHECK(checked > 5000);
  CHECK(seen.size() == 4);  // Building, Tree, Sky, Void all occurred
  // Without a label image every observation is Void.
  FeatureTracker unlabelled(scene.camera, TrackerOptions{});
  const TrackingResult r = unlabelled.Process(Frame(0, scene.Render(0, poses[0])));
  for (const FeatureObservation& o : r.observations) CHECK(o.label == SemanticClass::kVoid);
}

void CheckSameResults(const std::vector<TrackingResult>& a, const std::vector<TrackingResult>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(a[k].observations.size() == b[k].observations.size());
    CHECK(a[k].status == b[k].status);
    CHECK(a[k].message == b[k].message);
    CHECK(a[k].is_keyframe == b[k].is_keyframe);
    CHECK(a[k].median_parallax_px == b[k].median_parallax_px);
    CHECK(a[k].num_rejected == b[k].num_rejected);
    for (std::size_t i = 0; i < a[k].observations.size(); ++i) {
      const FeatureObservation& x = a[k].observations[i];
      const FeatureObservation& y = b[k].observations[i];
      CHECK(x.track_id == y.track_id);
      CHECK(x.pixel == y.pixel);
      CHECK(x.normalized == y.normalized);
      CHECK(x.descriptor == y.descriptor);
      CHECK(x.label_counts == y.label_counts);
    }
    REQUIRE(a[k].ended.size() == b[k].ended.size());
    for (std::size_t i = 0; i < a[k].ended.size(); ++i) {
      CHECK(a[k].ended[i].track_id == b[k].ended[i].track_id);
      CHECK(a[k].ended[i].reason == b[k].ended[i].reason);
    }
  }
}

TEST_CASE("FeatureTracker: the same frames twice give identical results", "[tracking][determinism]") {
  test::PlaneSequence scene = test::MakePlaneSequence(17);
  scene.has_car = true;
  scene.car_box = Eigen::AlignedBox2d(Eigen::Vector2d(100, 200), Eigen::Vector2d(260, 330));
  scene.car_velocity_px = Eigen::Vector2d(2.0, -2.0);
  scene.car_texture = test::MakeTexture(160, 130, 18, "test/car");
  constexpr int kFrames = 6;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d(0.001, 0.002, 0.0), Eigen::Vector3d(0.03, 0.0, 0.08));
  for (bool prior : {false, true}) {
    INFO("rotation prior " << prior);
    const auto a = RunPlane(scene, kFrames, poses, TrackerOptions{}, nullptr, prior);
    // The second run on one OpenCV thread: results must not depend on the thread count.
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    const auto b = RunPlane(scene, kFrames, poses, TrackerOptions{}, nullptr, prior);
    cv::setNumThreads(threads);
    int rejected = 0;
    for (const auto& r : a) rejected += r.num_rejected;
    CHECK(rejected > 0);  // the random parts (RANSAC) were exercised
    CheckSameResults(a, b);
  }
}

TEST_CASE("FeatureTracker: keyframes by parallax, by time; tracks end at max length",
          "[tracking][lifecycle]") {
  test::PlaneSequence scene = test::MakePlaneSequence(19);
  {
    // 2.5 px of flow per frame; parallax threshold 18 px: keyframes every 8 frames.
    constexpr int kFrames = 17;
    const std::vector<Rigid3d> poses =
        Poses(kFrames, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.05, 0.0, 0.0));
    TrackerOptions options;
    options.keyframe.min_parallax_px = 18.0;
    const auto results = RunPlane(scene, kFrames, poses, options);
    std::vector<int> keyframes;
    for (int k = 0; k < kFrames; ++k) {
      if (results[k].is_keyframe) keyframes.push_back(k);
    }
    CHECK(keyframes == std::vector<int>{0, 8, 16});
    CHECK(results[8].median_parallax_px == Approx(20.0).margin(0.3));
    // New tracks replace the ones that leave the view on the left.
    int born_later = 0, out_of_view = 0;
    for (int k = 1; k < kFrames; ++k) {
      born_later += results[k].num_new;
      for (const EndedTrack& e : results[k].ended) out_of_view += e.reason == TrackEndReason::kOutOfView;
    }
    CHECK(out_of_view > 20);
    CHECK(born_later >= out_of_view / 2);
    CHECK(results.back().observations.size() >= 700);
  }
  {
    // A static camera: only the time rule acts.
    TrackerOptions options;
    options.keyframe.max_interval_s = 0.5;
    FeatureTracker tracker(scene.camera, options);
    const Image8 image = scene.Render(0, Rigid3d());
    std::vector<int> keyframes;
    for (int k = 0; k < 22; ++k) {
      if (tracker.Process(Frame(k, image)).is_keyframe) keyframes.push_back(k);
    }
    CHECK(keyframes == std::vector<int>{0, 10, 20});
  }
  {
    // The length limit: every track ends after 7 observations and is replaced; that frame
    // is a keyframe (none of the last keyframe's tracks is left).
    TrackerOptions options;
    options.max_track_length = 7;
    FeatureTracker tracker(scene.camera, options);
    const Image8 image = scene.Render(0, Rigid3d());
    for (int k = 0; k < 9; ++k) {
      const TrackingResult r = tracker.Process(Frame(k, image));
      CHECK(r.is_keyframe == (k == 0 || k == 7));
      for (const FeatureObservation& o : r.observations) CHECK(o.track_length <= 7);
      if (k == 7) {
        REQUIRE(!r.ended.empty());
        for (const EndedTrack& e : r.ended) {
          CHECK(e.reason == TrackEndReason::kMaxLength);
          CHECK(e.track_length == 7);
        }
        CHECK(r.num_new > 500);
      }
    }
  }
}

TEST_CASE("FeatureTracker: detection on demand skips frames with enough live tracks",
          "[tracking][detection]") {
  test::PlaneSequence scene = test::MakePlaneSequence(24);
  const Image8 image = scene.Render(0, Rigid3d());
  // The right two thirds of the view turn blank: the tracks there are lost.
  Image8 blanked = image;
  for (int y = 0; y < blanked.height; ++y) {
    for (int x = 213; x < blanked.width; ++x) blanked(x, y) = 128;
  }
  TrackerOptions options;
  options.max_tracks = 2000;  // more than the image gives: every frame could refill
  options.detection.min_live_fraction = 0.25;  // detect below 500 live tracks
  SECTION("the live-fraction rule") {
    options.detection.at_keyframes = false;
    FeatureTracker tracker(scene.camera, options);
    const TrackingResult first = tracker.Process(Frame(0, image));
    CHECK(first.detection_ran);
    REQUIRE(first.num_new >= 600);
    REQUIRE(first.num_new < 2000);
    // Static camera, same image: the tracks continue (above 500), nothing is detected.
    const TrackingResult still = tracker.Process(Frame(1, image));
    REQUIRE(still.num_tracked >= 500);
    CHECK_FALSE(still.detection_ran);
    CHECK(still.num_detected == 0);
    CHECK(still.num_new == 0);
    // Two thirds of the tracks lost: fewer than 500 continue, so new tracks are sought.
    const TrackingResult depleted = tracker.Process(Frame(2, blanked));
    INFO("tracked " << depleted.num_tracked << " of " << first.num_new);
    REQUIRE(depleted.num_tracked < 500);
    CHECK(depleted.detection_ran);
    CHECK(depleted.num_detected > 0);
    CHECK(depleted.num_new > 0);
    for (const FeatureObservation& o : depleted.observations) {
      if (o.is_new) CHECK(o.pixel.x() < 213 + 3);  // only where there is texture
    }
    // Detecting on every frame below max_tracks (the refill-always behaviour).
    TrackerOptions always = options;
    always.detection.min_live_fraction = 1.0;
    FeatureTracker refill(scene.camera, always);
    refill.Process(Frame(0, image));
    CHECK(refill.Process(Frame(1, image)).detection_ran);
  }
  SECTION("the keyframe rule") {
    options.detection.min_live_fraction = 0.0;
    options.detection.at_keyframes = true;
    options.keyframe.max_interval_s = 0.24;  // a keyframe every 5 frames of a static camera
    FeatureTracker tracker(scene.camera, options);
    std::vector<int> keyframes, detections;
    for (int k = 0; k < 11; ++k) {
      const TrackingResult r = tracker.Process(Frame(k, image));
      if (r.is_keyframe) keyframes.push_back(k);
      if (r.detection_ran) detections.push_back(k);
    }
    CHECK(keyframes == std::vector<int>{0, 5, 10});
    CHECK(detections == keyframes);
  }
}

TEST_CASE("FeatureTracker: observations carry undistorted normalized coordinates",
          "[tracking][camera]") {
  test::PlaneSequence scene = test::MakePlaneSequence(20);
  PinholeRadtan camera = scene.camera;
  camera.k1 = -0.2;
  camera.k2 = 0.05;
  camera.p1 = 0.001;
  FeatureTracker tracker(camera, TrackerOptions{});
  const TrackingResult r = tracker.Process(Frame(0, scene.Render(0, Rigid3d())));
  REQUIRE(r.observations.size() > 500);
  for (const FeatureObservation& o : r.observations) {
    const Eigen::Vector3d ray = camera.Unproject(o.pixel).value();
    CHECK((o.normalized - ray.head<2>() / ray.z()).norm() < 1e-12);
    CHECK((camera.Distort(o.normalized).array() * Eigen::Array2d(camera.fx, camera.fy) +
           Eigen::Array2d(camera.cx, camera.cy) - o.pixel.array()).matrix().norm() < 1e-6);
  }
}

TEST_CASE("FeatureTracker: bad frames are input errors; a blank frame loses tracking",
          "[tracking][errors]") {
  test::PlaneSequence scene = test::MakePlaneSequence(21);
  FeatureTracker tracker(scene.camera, TrackerOptions{});
  CHECK_THROWS_WITH(tracker.Process(Frame(0, Image8(320, 240))),
                    Catch::Contains("320x240") && Catch::Contains("640x480"));
  CameraFrame bad_labels = Frame(0, scene.Render(0, Rigid3d()));
  bad_labels.labels = Image8(10, 10);
  CHECK_THROWS_AS(tracker.Process(bad_labels), InputError);
  const TrackingResult first = tracker.Process(Frame(1, scene.Render(0, Rigid3d())));
  CHECK(first.status == TrackingStatus::kOk);
  CHECK(first.is_keyframe);
  CHECK_THROWS_WITH(tracker.Process(Frame(1, scene.Render(0, Rigid3d()))),
                    Catch::Contains("timestamps must increase"));
  const TrackingResult blank = tracker.Process(Frame(2, Image8(640, 480, 128)));
  CHECK(blank.status == TrackingStatus::kTrackLost);
  CHECK(blank.observations.empty());
  CHECK(blank.num_lost == static_cast<int>(first.observations.size()));
  CHECK(blank.is_keyframe);
  const TrackingResult again = tracker.Process(Frame(3, Image8(640, 480, 128)));
  CHECK(again.status == TrackingStatus::kTooFewFeatures);
  CHECK_THROWS_AS(ReadOptions<TrackerOptions>(
                      ConfigDocument::FromString("klt: {window_px: 20}\n", "tracker.yaml")),
                  InputError);
}

TEST_CASE("FeatureTracker: the shipped preset equals the defaults", "[tracking][config]") {
  const char* dir = std::getenv("SEMNAV_SOURCE_DIR");
  REQUIRE(dir != nullptr);
  const TrackerOptions preset =
      LoadOptions<TrackerOptions>(std::filesystem::path(dir) / "configs/tracking/default.yaml");
  CHECK(EffectiveConfigYaml(preset) == EffectiveConfigYaml(TrackerOptions{}));
}

TEST_CASE("FeatureTracker + mode gate: tracks on a Vehicle-labelled region are gated out",
          "[tracking][gate]") {
  test::PlaneSequence scene = test::MakePlaneSequence(22);
  constexpr int kFrames = 10;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.04, 0.0, 0.0));
  // A parked car: canvas box labelled Vehicle, the rest Building; the segmentation flips 20%
  // of the labels to the other class (keyed per frame and pixel), so single observations
  // disagree and only the accumulated counts decide (for 9 observations the mode is wrong
  // with probability P(Binomial(9, 0.2) >= 5) = 2%).
  const Eigen::AlignedBox2d car(Eigen::Vector2d(200, 150), Eigen::Vector2d(420, 330));
  const RandomStream flips(23, "test/label_flips");
  GateOptions gate_options;  // tracking perspective, mode, min 3 observations
  GateLedger<TrackId> ledger{SemanticGate(gate_options)};
  FeatureTracker tracker(scene.camera, TrackerOptions{});
  std::map<std::int64_t, Eigen::Vector2d> birth_canvas;
  for (int k = 0; k < kFrames; ++k) {
    CameraFrame frame = Frame(k, scene.Render(k, poses[k]));
    const Eigen::Matrix3d canvas_from_image = scene.ImageFromCanvas(poses[k]).inverse();
    Image8 labels(640, 480);
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const bool on_car = car.contains(test::ApplyHomography(canvas_from_image, Eigen::Vector2d(x, y)));
        const bool flip = flips.At(k, static_cast<std::uint64_t>(y) * 640 + x).Bernoulli(0.2);
        labels(x, y) = LabelIndex(on_car != flip ? SemanticClass::kVehicle : SemanticClass::kBuilding);
      }
    }
    frame.labels = labels;
    const TrackingResult r = tracker.Process(frame);
    for (const FeatureObservation& o : r.observations) {
      if (o.is_new) birth_canvas[o.track_id.value] = test::ApplyHomography(canvas_from_image, o.pixel);
      ledger.Update(o.track_id, o.label_counts);
    }
    for (const EndedTrack& e : r.ended) {
      ledger.Update(e.track_id, e.label_counts);
      ledger.Freeze(e.track_id);
    }
  }
  Eigen::AlignedBox2d inner = car, outer = car;
  inner.min().array() += 8.0;
  inner.max().array() -= 8.0;
  outer.min().array() -= 8.0;
  outer.max().array() += 8.0;
  int car_tracks = 0, car_rejected = 0, other_tracks = 0, other_accepted = 0;
  for (const GateLogRow& row : ledger.LogRows()) {
    if (row.counts.NumLabelled() < 9) continue;  // long tracks only (odd: no ties)
    const Eigen::Vector2d c = birth_canvas.at(static_cast<std::int64_t>(row.id));
    if (inner.contains(c)) {
      ++car_tracks;
      car_rejected += row.verdict.decision == GateDecision::kReject;
      CHECK(row.verdict.semantic_class ==
            (row.verdict.Usable() ? SemanticClass::kBuilding : SemanticClass::kVehicle));
    } else if (!outer.contains(c)) {
      ++other_tracks;
      other_accepted += row.verdict.decision == GateDecision::kAccept;
    }
  }
  INFO("car tracks rejected " << car_rejected << "/" << car_tracks << ", others accepted "
                              << other_accepted << "/" << other_tracks);
  CHECK(car_tracks >= 50);
  CHECK(other_tracks >= 200);
  CHECK(car_rejected >= 0.95 * car_tracks);
  CHECK(other_accepted >= 0.95 * other_tracks);
  // The log of the run reads back.
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "semnav_tracking_gate_test" / "gate_log.csv";
  WriteGateLog(path, ledger.LogRows());
  CHECK(ReadGateLog(path) == ledger.LogRows());
  std::filesystem::remove_all(path.parent_path());
}

// Not a test: prints per-stage latencies and counts (run with "[.bench]"). Speed is measured
// and reported, not asserted.
TEST_CASE("FeatureTracker: latency at 640x480", "[.bench]") {
  test::PlaneSequence scene = test::MakePlaneSequence(30);
  scene.plane_normal = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  constexpr int kFrames = 30;
  const std::vector<Rigid3d> poses =
      Poses(kFrames, Eigen::Vector3d(0.0, 0.003, 0.002), Eigen::Vector3d(0.04, 0.01, 0.1));
  std::vector<CameraFrame> frames;
  for (int k = 0; k < kFrames; ++k) frames.push_back(Frame(k, scene.Render(k, poses[k])));
  const OrbExtractor extractor{OrbExtractorOptions{}};
  std::vector<double> orb_ms, orb_cpu;
  std::size_t orb_features = 0;
  for (const CameraFrame& f : frames) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = 1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
    orb_features += extractor.Extract(f.image).features.size();
    orb_cpu.push_back(1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC - cpu_start);
    orb_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  // Process CPU time as well: on a shared machine wall time mostly measures the others.
  const auto cpu_ms = [] { return 1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  std::vector<double> cpu;
  FeatureTracker tracker(scene.camera, TrackerOptions{});
  std::vector<double> detect, track, reject, total, features;
  for (const CameraFrame& f : frames) {
    const double cpu_start = cpu_ms();
    const TrackingResult r = tracker.Process(f);
    cpu.push_back(cpu_ms() - cpu_start);
    detect.push_back(r.timings.detect_ms);
    track.push_back(r.timings.track_ms);
    reject.push_back(r.timings.reject_ms);
    total.push_back(r.timings.total_ms);
    features.push_back(static_cast<double>(r.observations.size()));
  }
  std::printf("ORB extract: %.1f features/frame, median %.2f ms wall, %.2f ms CPU\n",
              static_cast<double>(orb_features) / kFrames, Median(orb_ms), Median(orb_cpu));
  std::printf("tracker: median features %.0f, detect %.2f ms, track %.2f ms, reject %.2f ms, "
              "total %.2f ms (medians over %d frames)\n",
              Median(features), Median(detect), Median(track), Median(reject), Median(total), kFrames);
  std::printf("tracker: median process CPU time %.2f ms per frame\n", Median(cpu));
}

}  // namespace
}  // namespace semnav
