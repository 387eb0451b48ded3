#include "nav/tracking/orb_extractor.h"

#include <catch2/catch.hpp>

#include "nav/core/errors.h"
#include "test/nav/tracking/synthetic_sequence.h"

namespace semnav {
namespace {

Image8 TexturedImage(std::uint64_t seed) {
  test::PlaneSequence s = test::MakePlaneSequence(seed);
  return s.Render(0, Rigid3d());
}

TEST_CASE("OrbExtractor: the paper's settings give >= 1000 spread features at 640x480",
          "[tracking][orb]") {
  const OrbExtractor extractor{OrbExtractorOptions{}};
  const Image8 image = TexturedImage(1);
  const OrbExtraction e = extractor.Extract(image);
  INFO("features " << e.features.size() << ", corners " << e.num_corners);
  CHECK(e.features.size() >= 1000);
  CHECK(e.features.size() <= 2000);
  // Budgets follow the geometric series of ORB-SLAM2 and sum to num_features.
  int budget = 0;
  for (int b : e.budget_per_level) budget += b;
  CHECK(budget == 2000);
  for (int i = 1; i + 1 < 8; ++i) CHECK(e.budget_per_level[i] < e.budget_per_level[i - 1]);
  CHECK(e.budget_per_level[0] == std::lround(2000 * (1 - 1 / 1.2) / (1 - std::pow(1 / 1.2, 8))));
  for (int i = 0; i < 8; ++i) {
    INFO("level " << i);
    CHECK(e.features_per_level[i] > 0);
    CHECK(e.features_per_level[i] <= e.budget_per_level[i]);
  }
  // Spread: every block of a 4x4 grid holds features; all lie inside the level-0 border.
  int blocks[4][4] = {};
  for (const OrbFeature& f : e.features) {
    CHECK(f.pixel.x() >= 18.5);
    CHECK(f.pixel.y() >= 18.5);
    CHECK(f.pixel.x() <= 640 - 18.5);
    CHECK(f.pixel.y() <= 480 - 18.5);
    CHECK(f.angle_deg >= 0.0);
    CHECK(f.angle_deg < 360.0);
    ++blocks[std::min(3, static_cast<int>(f.pixel.y() / 120))][std::min(3, static_cast<int>(f.pixel.x() / 160))];
  }
  for (auto& row : blocks) {
    for (int count : row) CHECK(count >= 20);
  }
}

TEST_CASE("OrbExtractor: a low-contrast cell gets features only through the fallback threshold",
          "[tracking][orb]") {
  Image8 image = TexturedImage(2);
  // A 120x120 region of 10-grey-level squares: below FAST 12, above FAST 7.
  const RandomStream stream(5, "test/low_contrast");
  for (int y = 180; y < 300; ++y) {
    for (int x = 260; x < 380; ++x) image(x, y) = 120;
  }
  for (int k = 0; k < 60; ++k) {
    RandomSequence r = stream.At(k);
    const int x0 = 262 + static_cast<int>(r.UniformInt(100)), y0 = 182 + static_cast<int>(r.UniformInt(100));
    const int w = 4 + static_cast<int>(r.UniformInt(12)), h = 4 + static_cast<int>(r.UniformInt(12));
    for (int y = y0; y < std::min(y0 + h, 298); ++y) {
      for (int x = x0; x < std::min(x0 + w, 378); ++x) image(x, y) = 130;
    }
  }
  const auto count_inside = [](const OrbExtraction& e) {
    int n = 0;
    for (const OrbFeature& f : e.features) {
      n += f.pixel.x() > 272 && f.pixel.x() < 368 && f.pixel.y() > 192 && f.pixel.y() < 288;
    }
    return n;
  };
  OrbExtractorOptions options;
  const OrbExtraction with_fallback = OrbExtractor(options).Extract(image);
  options.min_fast_threshold = options.initial_fast_threshold;
  const OrbExtraction without = OrbExtractor(options).Extract(image);
  INFO("inside with fallback " << count_inside(with_fallback) << ", without "
                               << count_inside(without));
  CHECK(with_fallback.num_fallback_cells > 0);
  CHECK(without.num_fallback_cells == 0);
  CHECK(count_inside(with_fallback) >= 5);
  CHECK(count_inside(without) == 0);
}

TEST_CASE("OrbExtractor: descriptors of the same corner in a shifted image agree",
          "[tracking][orb]") {
  const Image8 a = TexturedImage(3);
  Image8 b(a.width, a.height, 0);
  constexpr int kDx = 7, kDy = -5;  // integer shift: identical pixels, no resampling
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const int sx = x - kDx, sy = y - kDy;
      if (sx >= 0 && sy >= 0 && sx < a.width && sy < a.height) b(x, y) = a(sx, sy);
    }
  }
  const OrbExtractor extractor{OrbExtractorOptions{}};
  const OrbExtraction ea = extractor.Extract(a), eb = extractor.Extract(b);
  int same_corner = 0, matched = 0, close_random = 0, random_pairs = 0;
  for (const OrbFeature& fa : ea.features) {
    if (fa.level != 0) continue;
    for (const OrbFeature& fb : eb.features) {
      if (fb.level != 0) continue;
      if ((fb.pixel - fa.pixel - Eigen::Vector2d(kDx, kDy)).norm() < 0.1) {
        ++same_corner;
        matched += HammingDistance(fa.descriptor, fb.descriptor) <= 10;
        CHECK(std::abs(fa.angle_deg - fb.angle_deg) < 1e-9);
      } else if ((fb.pixel - fa.pixel).norm() > 50 && random_pairs < 5000) {
        ++random_pairs;
        close_random += HammingDistance(fa.descriptor, fb.descriptor) <= 10;
      }
    }
  }
  INFO("same corners " << same_corner << ", random pairs " << random_pairs);
  CHECK(same_corner > 50);
  CHECK(matched == same_corner);  // identical patches give identical descriptors
  CHECK(close_random < random_pairs / 100);
}

TEST_CASE("OrbExtractor: the same image twice gives identical features", "[tracking][orb]") {
  const Image8 image = TexturedImage(4);
  const OrbExtractor extractor{OrbExtractorOptions{}};
  const OrbExtraction a = extractor.Extract(image), b = extractor.Extract(image);
  REQUIRE(a.features.size() == b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    CHECK(a.features[i].pixel == b.features[i].pixel);
    CHECK(a.features[i].descriptor == b.features[i].descriptor);
    CHECK(a.features[i].angle_deg == b.features[i].angle_deg);
  }
}

TEST_CASE("OrbExtractor: a selection describes only the chosen features, as Extract does",
          "[tracking][orb]") {
  const OrbExtractor extractor{OrbExtractorOptions{}};
  const Image8 image = TexturedImage(8);
  const OrbExtraction full = extractor.Extract(image);
  REQUIRE(full.features.size() > 100);
  // Every third feature, in reverse order.
  std::size_t seen = 0;
  const OrbExtraction some = extractor.Extract(image, [&](const std::vector<OrbFeature>& detected) {
    seen = detected.size();
    std::vector<int> chosen;
    for (int i = static_cast<int>(detected.size()) - 1; i >= 0; i -= 3) {
      CHECK(detected[static_cast<std::size_t>(i)].descriptor == OrbDescriptor{});  // not yet described
      chosen.push_back(i);
    }
    return chosen;
  });
  CHECK(seen == full.features.size());
  CHECK(some.num_corners == full.num_corners);
  CHECK(some.num_fallback_cells == full.num_fallback_cells);
  REQUIRE(some.features.size() == (full.features.size() + 2) / 3);
  std::vector<int> per_level(full.features_per_level.size(), 0);
  for (std::size_t k = 0; k < some.features.size(); ++k) {
    const OrbFeature& a = some.features[k];
    const OrbFeature& b = full.features[full.features.size() - 1 - 3 * k];
    CHECK(a.pixel == b.pixel);
    CHECK(a.level == b.level);
    CHECK(a.response == b.response);
    CHECK(a.angle_deg == b.angle_deg);
    CHECK(a.descriptor == b.descriptor);
    ++per_level[static_cast<std::size_t>(a.level)];
  }
  CHECK(some.features_per_level == per_level);
  // Selecting nothing describes nothing; a repeated index is a programmer error.
  CHECK(extractor.Extract(image, [](const std::vector<OrbFeature>&) { return std::vector<int>{}; })
            .features.empty());
  CHECK_THROWS_AS(extractor.Extract(image, [](const std::vector<OrbFeature>&) {
                    return std::vector<int>{0, 0};
                  }),
                  InternalError);
}

TEST_CASE("OrbExtractorOptions: YAML mapping and validation", "[tracking][orb][config]") {
  const OrbExtractorOptions o = ReadOptions<OrbExtractorOptions>(ConfigDocument::FromString(
      "num_features: 500\nscale_factor: 1.5\nnum_levels: 4\n", "orb.yaml"));
  CHECK(o.num_features == 500);
  CHECK(o.num_levels == 4);
  CHECK_THROWS_WITH(ReadOptions<OrbExtractorOptions>(ConfigDocument::FromString(
                        "initial_fast_threshold: 5\nmin_fast_threshold: 9\n", "orb.yaml")),
                    Catch::Contains("min_fast_threshold"));
  CHECK_THROWS_WITH(ReadOptions<OrbExtractorOptions>(
                        ConfigDocument::FromString("num_featurs: 5\n", "orb.yaml")),
                    Catch::Contains("orb.yaml:1") && Catch::Contains("num_featurs"));
  // A tiny image gives no features rather than an error.
  CHECK(OrbExtractor(o).Extract(Image8(20, 20, 128)).features.empty());
}

}  // namespace
}  // namespace semnav
