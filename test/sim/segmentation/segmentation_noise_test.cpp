#include "sim/segmentation/segmentation_noise.h"

#include <catch2/catch.hpp>

#include <map>
#include <set>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "sim/segmentation/metrics.h"
#include "test/sim/segmentation/synthetic_street.h"
#include "test/support/process.h"

namespace semnav::sim {
namespace {

using Catch::Matchers::Contains;

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kFrames = 50;
constexpr std::uint8_t kVoid = LabelIndex(SemanticClass::kVoid);

SegmentationNoiseOptions Preset(const std::string& name) {
  return LoadSegmentationNoisePreset(name, test::SourceDir() / "configs");
}

// The street frames once, shared by the tests (they are pure functions of the frame index).
const std::vector<test::StreetFrame>& Street() {
  static const std::vector<test::StreetFrame> frames = [] {
    std::vector<test::StreetFrame> v;
    for (int k = 0; k < kFrames; ++k) v.push_back(test::MakeStreetFrame(kWidth, kHeight, k));
    return v;
  }();
  return frames;
}

ConfusionMatrix DriveConfusion(const SegmentationNoise& noise, int frames = kFrames) {
  ConfusionMatrix total;
  for (int k = 0; k < frames; ++k) {
    const test::StreetFrame& f = Street()[k];
    total += ComputeConfusion(f.labels, noise.Apply(f.labels, f.instances, k));
  }
  return total;
}

// Wrong-pixel mask of one frame (void ground truth is never wrong).
std::vector<bool> WrongMask(const Image8& gt, const Image8& predicted) {
  std::vector<bool> wrong(gt.data.size());
  for (std::size_t i = 0; i < gt.data.size(); ++i) {
    wrong[i] = gt.data[i] != kVoid && predicted.data[i] != gt.data[i];
  }
  return wrong;
}

// How wrong pixels cluster in space and time, against the chance level of independent
// errors at the same per-class rates (classes err at different rates, so a wrong pixel's
// neighbour is more often wrong than the global rate even without any correlation).
struct Correlations {
  double error_rate = 0.0;              // wrong / non-void
  double neighbour_given_wrong = 0.0;   // P(right neighbour wrong | pixel wrong)
  double neighbour_chance = 0.0;        // the same for independent errors
  double next_frame_given_wrong = 0.0;  // P(same pixel wrong in frame k+1 | wrong in frame k)
  double next_frame_chance = 0.0;       // the same for independent errors
};

Correlations Measure(const SegmentationNoise& noise, int frames) {
  std::int64_t wrong = 0, valid = 0, pairs = 0, pairs_wrong = 0, temporal = 0, temporal_wrong = 0;
  double pairs_chance = 0.0, temporal_chance = 0.0;
  std::vector<bool> previous;
  for (int k = 0; k < frames; ++k) {
    const test::StreetFrame& f = Street()[k];
    const SegmentationNoiseFrame out = noise.Process(f.labels, f.instances, k);
    const std::vector<bool> mask = WrongMask(f.labels, out.labels);
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * kWidth + x;
        if (f.labels.data[i] == kVoid) continue;
        ++valid;
        if (!mask[i]) continue;
        ++wrong;
        if (x + 1 < kWidth && f.labels.data[i + 1] != kVoid) {
          ++pairs;
          pairs_wrong += mask[i + 1];
          pairs_chance += out.error_rate[f.labels.data[i + 1]];
        }
      }
    }
    if (!previous.empty()) {
      for (std::size_t i = 0; i < mask.size(); ++i) {
        if (!previous[i] || f.labels.data[i] == kVoid) continue;
        ++temporal;
        temporal_wrong += mask[i];
        temporal_chance += out.error_rate[f.labels.data[i]];
      }
    }
    previous = mask;
  }
  Correlations c;
  c.error_rate = static_cast<double>(wrong) / valid;
  c.neighbour_given_wrong = static_cast<double>(pairs_wrong) / pairs;
  c.neighbour_chance = pairs_chance / pairs;
  c.next_frame_given_wrong = static_cast<double>(temporal_wrong) / temporal;
  c.next_frame_chance = temporal_chance / temporal;
  return c;
}

TEST_CASE("SegmentationNoise: the measured label-error rate matches the configured one",
          "[segmentation][rate]") {
  for (const std::string preset : {"segnet", "perfect"}) {
    for (const double rate : {0.05, 0.10, 0.20, 0.40}) {
      SegmentationNoiseOptions options = Preset(preset);
      options.label_error_rate = rate;
      const SegmentationNoise noise(options, 7);
      const SegmentationMetrics m =
          ComputeMetrics(DriveConfusion(noise, preset == "segnet" ? kFrames : 20));
      INFO(preset << " configured " << rate << " measured " << m.error_rate);
      CHECK(m.error_rate == Approx(rate).margin(0.01));
    }
  }
}

TEST_CASE("SegmentationNoise: the segnet presets meet their per-class recall targets",
          "[segmentation][preset]") {
  for (const std::string preset : {"segnet", "segnet_lowrank"}) {
    const SegmentationNoiseOptions options = Preset(preset);
    const SegmentationNoise noise(options, 11);
    const ConfusionMatrix c = DriveConfusion(noise);
    const SegmentationMetrics m = ComputeMetrics(c);
    double expected_correct = 0.0;
    for (int k = 0; k < kNumSemanticClasses; ++k) {
      REQUIRE(m.class_accuracy[k].has_value());  // the street has every class
      INFO(preset << " " << Name(kAllSemanticClasses[k]) << " target "
                  << options.class_recall.value[k] << " measured " << *m.class_accuracy[k]);
      CHECK(*m.class_accuracy[k] == Approx(options.class_recall.value[k]).margin(0.01));
      expected_correct += options.class_recall.value[k] * c.GroundTruthTotal(k);
    }
    // The global accuracy follows from the class frequencies.
    CHECK(m.global_accuracy == Approx(expected_correct / c.Total()).margin(0.005));
  }
}

TEST_CASE("ExpectedConfusion: the presets reproduce the paper's table on the town mix",
          "[segmentation][preset]") {
  // Pixel shares of the classes in the default town drive (winter_morning, every 10th of its
  // 3601 frames, `semnav eval seg --json`, key class_pixels), on which the presets are
  // calibrated (docs/segmentation_noise.md "Presets"). Sky, Building, Pole, RoadMarking,
  // Road, Pavement, Tree, SignSymbol, Fence, Vehicle, Pedestrian, Bike.
  const std::array<double, kNumSemanticClasses> town = {0.1522, 0.2870, 0.0049, 0.0220,
                                                        0.4248, 0.0280, 0.0113, 0.0008,
                                                        0.0034, 0.0655, 0.0001, 0.0001};
  struct Row {
    std::string preset;
    double global, class_average, mean_iou;  // the paper's table [-]
  };
  double previous_mean_iou = 2.0;
  for (const Row& row : {Row{"segnet", 0.900207, 0.72097, 0.6015},
                         Row{"segnet_lowrank", 0.86965, 0.74292, 0.5603}}) {
    const SegmentationMetrics m = ComputeMetrics(ExpectedConfusion(Preset(row.preset), town));
    INFO(row.preset << ": global " << m.global_accuracy << " class average "
                    << m.class_average_accuracy << " mean IoU " << m.mean_iou);
    CHECK(m.class_average_accuracy == Approx(row.class_average).margin(1e-4));
    // The global accuracy follows from the class mix and the recalls alone: the paper's within
    // its ±1 point on the town mix.
    CHECK(m.global_accuracy == Approx(row.global).margin(0.01));
    // ExpectedConfusion draws every error from the rows, while a drive's bleed errors take
    // the class across the edge and so also land on thin, rare classes; its mean IoU is
    // therefore above the one measured on the drive (which `eval seg` matches to the paper,
    // docs/segmentation_noise.md), and the low-rank model stays below SegNet.
    CHECK(m.mean_iou >= row.mean_iou - 0.01);
    CHECK(m.mean_iou < previous_mean_iou);
    previous_mean_iou = m.mean_iou;
  }
}

TEST_CASE("SegmentationNoise: errors come in spatially correlated regions",
          "[segmentation][spatial]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.label_error_rate = 0.10;
  const Correlations blobs = Measure(SegmentationNoise(options, 3), 10);
  INFO("P(neighbour wrong | wrong) = " << blobs.neighbour_given_wrong << ", chance "
                                       << blobs.neighbour_chance << ", rate " << blobs.error_rate);
  CHECK(blobs.neighbour_given_wrong > 3.0 * blobs.neighbour_chance);

  // Control: independent per-pixel errors are not correlated, so the measure can tell.
  options.weights = {0.0, 0.0, 1.0, 0.0};
  const Correlations salt = Measure(SegmentationNoise(options, 3), 10);
  INFO("salt and pepper: P(neighbour wrong | wrong) = " << salt.neighbour_given_wrong << ", chance "
                                                        << salt.neighbour_chance);
  CHECK(salt.neighbour_given_wrong == Approx(salt.neighbour_chance).epsilon(0.1));
}

TEST_CASE("SegmentationNoise: errors persist over consecutive frames", "[segmentation][temporal]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.label_error_rate = 0.10;
  const Correlations persistent = Measure(SegmentationNoise(options, 5), 20);
  INFO("P(wrong at k+1 | wrong at k) = " << persistent.next_frame_given_wrong << ", chance "
                                         << persistent.next_frame_chance);
  CHECK(persistent.next_frame_given_wrong > 3.0 * persistent.next_frame_chance);

  options.weights = {0.0, 0.0, 1.0, 0.0};
  const Correlations salt = Measure(SegmentationNoise(options, 5), 20);
  INFO("salt and pepper: P(wrong at k+1 | wrong at k) = " << salt.next_frame_given_wrong
                                                          << ", chance " << salt.next_frame_chance);
  CHECK(salt.next_frame_given_wrong == Approx(salt.next_frame_chance).epsilon(0.1));
}

TEST_CASE("SegmentationNoise: whole instances are relabelled for stretches of frames",
          "[segmentation][instance]") {
  const SegmentationNoise noise(Preset("segnet"), 13);
  std::map<std::uint16_t, int> longest_run, run;
  int whole_events = 0;
  for (int k = 0; k < kFrames; ++k) {
    const test::StreetFrame& f = Street()[k];
    const SegmentationNoiseFrame out = noise.Process(f.labels, f.instances, k);
    // Find wholly relabelled instances from the images themselves.
    std::map<std::uint16_t, std::pair<int, int>> pixels_wrong;  // id -> (pixels, wrong)
    for (std::size_t i = 0; i < f.labels.data.size(); ++i) {
      const std::uint16_t id = f.instances.data[i];
      if (id == 0 || f.labels.data[i] == kVoid) continue;
      auto& [n, w] = pixels_wrong[id];
      ++n;
      w += out.labels.data[i] != f.labels.data[i];
    }
    std::vector<std::uint16_t> whole;
    for (const auto& [id, nw] : pixels_wrong) {
      if (nw.first == nw.second) whole.push_back(id);
    }
    for (std::uint16_t id : out.relabelled_instances) {
      CHECK(std::find(whole.begin(), whole.end(), id) != whole.end());
    }
    whole_events += static_cast<int>(out.relabelled_instances.size());
    for (auto& [id, r] : run) {
      if (std::find(out.relabelled_instances.begin(), out.relabelled_instances.end(), id) ==
          out.relabelled_instances.end()) {
        r = 0;
      }
    }
    for (std::uint16_t id : out.relabelled_instances) {
      longest_run[id] = std::max(longest_run[id], ++run[id]);
    }
  }
  INFO("whole-instance events: " << whole_events);
  CHECK(whole_events > 0);
  int longest = 0;
  for (const auto& [id, r] : longest_run) longest = std::max(longest, r);
  CHECK(longest >= 3);  // a stretch of frames, not a flicker
}

TEST_CASE("SegmentationNoise: bleed relabels pixels near an edge with the class across it",
          "[segmentation][bleed]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.weights = {0.0, 1.0, 0.0, 0.0};
  const int w = options.bleed_width_px;
  const SegmentationNoise noise(options, 17);
  const test::StreetFrame& f = Street()[4];
  const SegmentationNoiseFrame out = noise.Process(f.labels, f.instances, 4);
  int bleed = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (out.mechanism(x, y) != static_cast<std::uint8_t>(NoiseMechanism::kBleed)) continue;
      ++bleed;
      bool found = false;  // the new label occurs in the ground truth within the bleed width
      for (int dy = -w; dy <= w && !found; ++dy) {
        for (int dx = -w; dx <= w && !found; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= kWidth || yy >= kHeight) continue;
          found = dx * dx + dy * dy <= w * w && f.labels(xx, yy) == out.labels(x, y);
        }
      }
      REQUIRE(found);
    }
  }
  CHECK(bleed > 0);
}

TEST_CASE("SegmentationNoise: wrong labels follow the confusion targets",
          "[segmentation][confusion]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.weights = {0.0, 0.0, 1.0, 0.0};  // per-pixel draws: an unbiased sample of the rows
  options.label_error_rate = 0.3;
  const ConfusionMatrix c = DriveConfusion(SegmentationNoise(options, 19), 10);
  for (int gt = 0; gt < kNumSemanticClasses; ++gt) {
    const auto& row = options.confusion.row[gt].weight;
    double weight_sum = 0.0;
    for (double v : row) weight_sum += v;
    const std::int64_t errors = c.GroundTruthTotal(gt) - c.counts[gt][gt];
    if (errors < 5000) continue;
    for (int p = 0; p < kNumSemanticClasses; ++p) {
      if (p == gt) continue;
      const double share = static_cast<double>(c.counts[gt][p]) / errors;
      INFO(Name(kAllSemanticClasses[gt]) << " -> " << Name(kAllSemanticClasses[p]));
      CHECK(share == Approx(row[p] / weight_sum).margin(0.04));
    }
  }
}

TEST_CASE("SegmentationNoise: the perfect preset returns the ground truth; void stays void",
          "[segmentation]") {
  const test::StreetFrame& f = Street()[0];
  CHECK(SegmentationNoise(Preset("perfect"), 1).Apply(f.labels, f.instances, 0) == f.labels);
  SegmentationNoiseOptions options = Preset("segnet");
  options.label_error_rate = 0.4;
  const Image8 noisy = SegmentationNoise(options, 1).Apply(f.labels, f.instances, 0);
  for (std::size_t i = 0; i < f.labels.data.size(); ++i) {
    CHECK(((f.labels.data[i] == kVoid) == (noisy.data[i] == kVoid)));
  }
  // Without an instance image the model still meets the rate.
  const SegmentationNoiseFrame out = SegmentationNoise(options, 1).Process(f.labels, Image16(), 0);
  CHECK(ComputeMetrics(ComputeConfusion(f.labels, out.labels)).error_rate ==
        Approx(0.4).margin(0.002));
  CHECK(out.relabelled_instances.empty());
}

TEST_CASE("SegmentationNoise: deterministic per seed, per frame and at any thread count",
          "[segmentation][determinism]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.weights = {0.2, 0.3, 0.1, 0.4};  // every mechanism
  const SegmentationNoise a(options, 42), b(options, 42), other(options, 43);
  const int k = 9;
  const test::StreetFrame& f = Street()[k];
  // Frames 0..k in sequence, then frame k from a fresh model.
  Image8 in_sequence;
  for (int j = 0; j <= k; ++j) in_sequence = a.Apply(Street()[j].labels, Street()[j].instances, j);
  const Image8 alone = b.Apply(f.labels, f.instances, k);
  CHECK(in_sequence == alone);
  CHECK(other.Apply(f.labels, f.instances, k) != alone);
  CHECK(a.Apply(f.labels, f.instances, k + 1) != alone);

  Image8 one_thread, two_threads;
  tbb::task_arena(1).execute([&] { one_thread = a.Apply(f.labels, f.instances, k); });
  tbb::task_arena(2).execute([&] { two_threads = a.Apply(f.labels, f.instances, k); });
  CHECK(one_thread == alone);
  CHECK(two_threads == alone);
}

// Every field of two Process() results is the same.
void CheckSameFrame(const SegmentationNoiseFrame& a, const SegmentationNoiseFrame& b) {
  CHECK(a.labels == b.labels);
  CHECK(a.mechanism == b.mechanism);
  CHECK(a.ground_truth_pixels == b.ground_truth_pixels);
  CHECK(a.wrong_pixels == b.wrong_pixels);
  CHECK(a.error_rate == b.error_rate);
  CHECK(a.relabelled_instances == b.relabelled_instances);
}

TEST_CASE("SegmentationNoise: Process is the same whatever ran before it and concurrently",
          "[segmentation][determinism]") {
  // Process() reuses its working arrays between calls on a thread; a result must not depend
  // on the frames (of other sizes) processed before it, nor on calls running at the same
  // time on other threads or nested on the same one, nor on the thread count.
  SegmentationNoiseOptions options = Preset("segnet");
  options.weights = {0.2, 0.3, 0.1, 0.4};  // every mechanism
  options.bleed_width_px = 4;
  const SegmentationNoise noise(options, 17);
  std::vector<std::pair<Image8, Image16>> cases;
  for (int k : {3, 4, 5}) cases.emplace_back(Street()[k].labels, Street()[k].instances);
  const test::StreetFrame big = test::MakeStreetFrame(2 * kWidth, 2 * kHeight, 6);
  cases.emplace_back(big.labels, big.instances);
  const test::StreetFrame small = test::MakeStreetFrame(160, 120, 7);
  cases.emplace_back(small.labels, Image16());
  const std::size_t n = cases.size();
  auto process = [&](std::size_t k) {
    return noise.Process(cases[k].first, cases[k].second, static_cast<std::int64_t>(k) + 3);
  };
  std::vector<SegmentationNoiseFrame> forward(n), backward(n), concurrent(n), nested(n);
  tbb::task_arena(1).execute([&] {
    for (std::size_t k = 0; k < n; ++k) forward[k] = process(k);
  });
  tbb::task_arena(2).execute([&] {
    for (std::size_t k = n; k-- > 0;) backward[k] = process(k);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) { concurrent[k] = process(k); });
    // Outer tasks whose Process() waits in its own parallel loops: a waiting thread may run
    // another outer task, i.e. Process() nested in Process() on one thread.
    tbb::parallel_for(std::size_t{0}, 4 * n, [&](std::size_t j) {
      const std::size_t k = j % n;
      SegmentationNoiseFrame f = process(k);
      if (j < n) nested[k] = std::move(f);
    });
  });
  for (std::size_t k = 0; k < n; ++k) {
    INFO("case " << k);
    CHECK(forward[k].wrong_pixels != std::array<std::int64_t, kNumSemanticClasses>{});
    CheckSameFrame(forward[k], backward[k]);
    CheckSameFrame(forward[k], concurrent[k]);
    CheckSameFrame(forward[k], nested[k]);
  }
}

TEST_CASE("SegmentationNoise: meets the budget on degenerate and random images",
          "[segmentation][rate]") {
  SegmentationNoiseOptions options = Preset("segnet");
  options.weights = {0.25, 0.25, 0.25, 0.25};
  options.instance_event_probability = 1.0;
  RandomStream images(99, "test/images");
  std::vector<std::pair<Image8, Image16>> cases;
  cases.emplace_back(Image8(1, 1, LabelIndex(SemanticClass::kRoad)), Image16(1, 1, 3));
  cases.emplace_back(Image8(9, 7, kVoid), Image16());
  cases.emplace_back(Image8(12, 10, LabelIndex(SemanticClass::kPole)), Image16(12, 10, 1));
  Image8 checker(16, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) checker(x, y) = ((x + y) % 2) ? 2 : kVoid;
  }
  cases.emplace_back(checker, Image16());
  for (int n = 0; n < 4; ++n) {
    Image8 labels(17 + n, 13);
    Image16 ids(17 + n, 13);
    for (std::size_t i = 0; i < labels.data.size(); ++i) {
      RandomSequence r = images.At(n, i);
      const std::uint64_t v = r.UniformInt(kNumSemanticClasses + 1);
      labels.data[i] = v == kNumSemanticClasses ? kVoid : static_cast<std::uint8_t>(v);
      ids.data[i] = static_cast<std::uint16_t>(r.UniformInt(4));
    }
    cases.emplace_back(labels, ids);
  }
  for (const double rate : {-1.0, 0.0, 0.3, 1.0}) {
    options.label_error_rate = rate;
    const SegmentationNoise noise(options, 5);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const auto& [labels, ids] = cases[k];
      const SegmentationNoiseFrame out = noise.Process(labels, ids, static_cast<std::int64_t>(k));
      const ConfusionMatrix m = ComputeConfusion(labels, out.labels);
      for (int c = 0; c < kNumSemanticClasses; ++c) {
        INFO("case " << k << " rate " << rate << " class " << c);
        CHECK(m.GroundTruthTotal(c) == out.ground_truth_pixels[c]);
        CHECK(m.GroundTruthTotal(c) - m.counts[c][c] == out.wrong_pixels[c]);
        CHECK(std::abs(static_cast<double>(out.wrong_pixels[c]) -
                       out.error_rate[c] * static_cast<double>(out.ground_truth_pixels[c])) < 1.0);
      }
      if (rate == 0.0) CHECK(out.labels == labels);
      if (rate == 1.0 && m.Total() > 0) CHECK(ComputeMetrics(m).global_accuracy == 0.0);
    }
  }
}

TEST_CASE("SegmentationNoise: rejects bad label images", "[segmentation][errors]") {
  const SegmentationNoise noise(Preset("segnet"), 1);
  Image8 labels(4, 3, 0);
  labels(2, 1) = 12;
  CHECK_THROWS_WITH(noise.Apply(labels, Image16(), 0), Contains("(2, 1) has label 12"));
  CHECK_THROWS_AS(noise.Apply(Image8(4, 3, 0), Image16(3, 4, 0), 0), InputError);
  CHECK_THROWS_WITH(noise.Apply(Image8(4, 3, 0), Image16(), -1), Contains("frame index -1"));
}

TEST_CASE("FrameErrorRates: scales the class rates to the target and saturates at 1",
          "[segmentation][rate]") {
  SegmentationNoiseOptions options;     // perfect
  options.class_recall.value[0] = 0.9;  // r = 0.1
  options.class_recall.value[1] = 0.5;  // r = 0.5
  std::array<std::int64_t, kNumSemanticClasses> n{};
  n[0] = 100;
  n[1] = 100;
  options.label_error_rate = 0.3;  // 60 of 200: s r0 100 + s r1 100 = 60 -> s = 1
  std::array<double, kNumSemanticClasses> p = FrameErrorRates(options, n);
  CHECK(p[0] == Approx(0.1));
  CHECK(p[1] == Approx(0.5));
  options.label_error_rate = 0.75;  // class 1 saturates: 100 + s 0.1 100 = 150 -> s = 5
  p = FrameErrorRates(options, n);
  CHECK(p[1] == 1.0);
  CHECK(p[0] == Approx(0.5));
  options.label_error_rate = 1.0;
  p = FrameErrorRates(options, n);
  CHECK(p[0] == 1.0);
  CHECK(p[1] == 1.0);
  options.label_error_rate = -1.0;  // the preset's own
  CHECK(FrameErrorRates(options, n)[0] == Approx(0.1));
  // A perfect preset with a rate errs uniformly.
  SegmentationNoiseOptions perfect;
  perfect.label_error_rate = 0.2;
  p = FrameErrorRates(perfect, n);
  CHECK(p[0] == Approx(0.2));
  CHECK(p[5] == Approx(0.2));
}

}  // namespace
}  // namespace semnav::sim
