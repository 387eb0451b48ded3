#include "sim/segmentation/segmentation_noise_options.h"

#include <catch2/catch.hpp>

#include "test/support/process.h"

namespace semnav::sim {
namespace {

using Catch::Matchers::Contains;

std::filesystem::path Configs() { return test::SourceDir() / "configs"; }

SegmentationNoiseOptions FromYaml(const std::string& text) {
  return ReadOptions<SegmentationNoiseOptions>(ConfigDocument::FromString(text, "noise.yaml"));
}

double Recall(const SegmentationNoiseOptions& o, SemanticClass c) {
  return o.class_recall.value[LabelIndex(c)];
}

TEST_CASE("Noise presets: segnet and segnet_lowrank carry the paper's per-class accuracy",
          "[segmentation][config]") {
  const SegmentationNoiseOptions segnet = LoadSegmentationNoisePreset("segnet", Configs());
  CHECK(segnet.name == "segnet");
  CHECK(Recall(segnet, SemanticClass::kSky) == Approx(0.9043));
  CHECK(Recall(segnet, SemanticClass::kBuilding) == Approx(0.9372));
  CHECK(Recall(segnet, SemanticClass::kPole) == Approx(0.5672));
  CHECK(Recall(segnet, SemanticClass::kRoad) == Approx(0.9588));
  CHECK(Recall(segnet, SemanticClass::kTree) == Approx(0.9304));
  CHECK(Recall(segnet, SemanticClass::kVehicle) == Approx(0.8966));
  CHECK(Recall(segnet, SemanticClass::kSignSymbol) == Approx(0.5624));
  CHECK(Recall(segnet, SemanticClass::kFence) == Approx(0.6154));
  CHECK(Recall(segnet, SemanticClass::kPedestrian) == Approx(0.9852));
  CHECK(Recall(segnet, SemanticClass::kBike) == Approx(0.8623));
  const SegmentationNoiseOptions low = LoadSegmentationNoisePreset("segnet_lowrank", Configs());
  // The low-rank preset lowers five large classes by 0.9 points so that the global accuracy
  // of every town drive is within the paper's ±1 (configs/noise/segnet_lowrank.yaml); every
  // listed class stays within the ±1 point of the paper that issue #5 allows.
  const std::pair<SemanticClass, double> paper_low[] = {
      {SemanticClass::kSky, 0.9368},      {SemanticClass::kBuilding, 0.7990},
      {SemanticClass::kPole, 0.4374},     {SemanticClass::kRoad, 0.9500},
      {SemanticClass::kTree, 0.9296},     {SemanticClass::kVehicle, 0.8101},
      {SemanticClass::kSignSymbol, 0.6131}, {SemanticClass::kFence, 0.5619},
      {SemanticClass::kPedestrian, 0.8722}, {SemanticClass::kBike, 0.7447}};
  for (const auto& [c, paper] : paper_low) {
    INFO(Name(c));
    CHECK(Recall(low, c) == Approx(paper).margin(0.0095));
  }
  CHECK(Recall(low, SemanticClass::kPole) == Approx(0.4374));  // unchanged classes exact
  CHECK(Recall(low, SemanticClass::kBike) == Approx(0.7447));
  // The class average over all 12 classes is the paper's (Pavement and RoadMarking chosen so).
  for (const auto& [options, average] : {std::pair{segnet, 0.72097}, std::pair{low, 0.74292}}) {
    double sum = 0.0;
    for (double r : options.class_recall.value) sum += r;
    CHECK(sum / kNumSemanticClasses == Approx(average).margin(1e-4));
  }
  const SegmentationNoiseOptions perfect = LoadSegmentationNoisePreset("perfect", Configs());
  for (double r : perfect.class_recall.value) CHECK(r == 1.0);
  CHECK(perfect.label_error_rate < 0.0);
}

TEST_CASE("Noise presets: overrides apply and unknown or unsafe names are refused",
          "[segmentation][config]") {
  const SegmentationNoiseOptions o = LoadSegmentationNoisePreset(
      "segnet", Configs(),
      {ParseConfigOverride("label_error_rate=0.2"), ParseConfigOverride("class_recall.Sky=0.5")});
  CHECK(o.label_error_rate == 0.2);
  CHECK(Recall(o, SemanticClass::kSky) == 0.5);
  CHECK_THROWS_WITH(LoadSegmentationNoisePreset("nosuch", Configs()),
                    Contains("available: perfect, segnet, segnet_lowrank"));
  CHECK_THROWS_WITH(LoadSegmentationNoisePreset("../noise/segnet", Configs()),
                    Contains("may only contain"));
  CHECK_THROWS_WITH(LoadSegmentationNoisePreset("segnet", Configs(),
                                                {ParseConfigOverride("label_error_rate=1.5")}),
                    Contains("label_error_rate"));
}

TEST_CASE("SegmentationNoiseOptions: bad YAML names the key and line", "[segmentation][config]") {
  CHECK_THROWS_WITH(FromYaml("class_recall:\n  Car: 0.5\n"),
                    Contains("noise.yaml:2: class_recall.Car: unknown key 'Car'"));
  CHECK_THROWS_WITH(FromYaml("class_recall: {Sky: 1.5}\n"), Contains("class_recall.Sky"));
  CHECK_THROWS_WITH(FromYaml("confusion: {Sky: {Sky: 1}}\n"),
                    Contains("cannot be confused with itself"));
  CHECK_THROWS_WITH(FromYaml("weights: {instance: 0, bleed: 0, pixel: 0, blob: 0}\n"),
                    Contains("weights"));
  CHECK_THROWS_WITH(FromYaml("bleed_width_px: 0\n"), Contains("bleed_width_px"));
  CHECK_THROWS_WITH(FromYaml("blob_scale_px: -3\n"), Contains("blob_scale_px"));
}

TEST_CASE("SegmentationNoiseOptions: the effective config reloads to the same options",
          "[segmentation][config]") {
  const SegmentationNoiseOptions a = LoadSegmentationNoisePreset("segnet_lowrank", Configs());
  const std::string yaml = EffectiveConfigYaml(a);
  const SegmentationNoiseOptions b = FromYaml(yaml);
  CHECK(EffectiveConfigYaml(b) == yaml);
  CHECK(b.class_recall.value == a.class_recall.value);
  for (int c = 0; c < kNumSemanticClasses; ++c) {
    CHECK(b.confusion.row[c].weight == a.confusion.row[c].weight);
  }
  CHECK(b.weights.bleed == a.weights.bleed);
}

}  // namespace
}  // namespace semnav::sim
