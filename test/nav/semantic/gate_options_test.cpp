#include "nav/semantic/gate_options.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "nav/semantic/gate.h"

namespace semnav {
namespace {

std::filesystem::path SourceDir() {
  const char* dir = std::getenv("SEMNAV_SOURCE_DIR");
  return dir ? std::filesystem::path(dir) : std::filesystem::path(".");
}

using C = SemanticClass;

TEST_CASE("Gate presets: class sets per perspective follow the paper", "[semantic][config]") {
  const SemanticGate tracking(LoadGateOptions(SourceDir() / "configs/gates/tracking.yaml"));
  const SemanticGate mapping(LoadGateOptions(SourceDir() / "configs/gates/mapping.yaml"));
  const SemanticGate navigation(LoadGateOptions(SourceDir() / "configs/gates/navigation.yaml"));
  CHECK(tracking.options().perspective == GatePerspective::kTracking);
  CHECK(mapping.options().perspective == GatePerspective::kMapping);
  CHECK(navigation.options().perspective == GatePerspective::kNavigation);
  for (C c : {C::kPedestrian, C::kVehicle, C::kBike, C::kSky}) {
    CHECK_FALSE(tracking.IsValid(c));
    CHECK_FALSE(mapping.IsValid(c));
    CHECK_FALSE(navigation.IsValid(c));
  }
  CHECK(tracking.IsValid(C::kRoad));
  CHECK_FALSE(mapping.IsValid(C::kRoad));
  CHECK_FALSE(navigation.IsValid(C::kRoad));
  for (C c : {C::kPole, C::kRoadMarking, C::kPavement, C::kSignSymbol, C::kTree, C::kBuilding,
              C::kFence}) {
    CHECK(tracking.IsValid(c));
    CHECK(mapping.IsValid(c));
    CHECK(navigation.IsValid(c));
  }
  CHECK(mapping.options().policy == GatePolicy::kMode);
  // The compiled presets (the defaults of odometry, map building and navigation) are the files.
  for (const auto& [perspective, file] : {std::pair{GatePerspective::kTracking, "tracking"},
                                          std::pair{GatePerspective::kMapping, "mapping"},
                                          std::pair{GatePerspective::kNavigation, "navigation"}}) {
    INFO(file);
    const SemanticGate compiled(PaperGateOptions(perspective));
    const SemanticGate preset(LoadGateOptions(SourceDir() / "configs/gates" / (std::string(file) + ".yaml")));
    CHECK(compiled.options().perspective == preset.options().perspective);
    CHECK(compiled.options().policy == preset.options().policy);
    CHECK(compiled.options().min_observations == preset.options().min_observations);
    for (C c : kAllSemanticClasses) CHECK(compiled.IsValid(c) == preset.IsValid(c));
  }
}

TEST_CASE("Gate presets: the bayes mapping preset reads Pavement seen as Road as Pavement",
          "[semantic][config]") {
  const SemanticGate bayes(LoadGateOptions(SourceDir() / "configs/gates/mapping_bayes.yaml"));
  const SemanticGate mode(LoadGateOptions(SourceDir() / "configs/gates/mapping.yaml"));
  CHECK(bayes.options().policy == GatePolicy::kBayes);
  LabelHistogram h;
  h.counts[LabelIndex(C::kBuilding)] = 10;
  CHECK(bayes.Decide(h).Usable());
  h = {};
  h.counts[LabelIndex(C::kVehicle)] = 10;
  CHECK_FALSE(bayes.Decide(h).Usable());
  // SegNet labels a large share of true pavement as Road, but true road rarely as Pavement:
  // 6 Road / 4 Pavement labels are most likely pavement (valid for mapping); the mode says
  // Road (rejected).
  h = {};
  h.counts[LabelIndex(C::kRoad)] = 6;
  h.counts[LabelIndex(C::kPavement)] = 4;
  CHECK_FALSE(mode.Decide(h).Usable());
  const GateVerdict v = bayes.Decide(h);
  CHECK(v.Usable());
  CHECK(v.semantic_class == C::kPavement);
}

TEST_CASE("Gate options: an unknown class name is an InputError naming file and line",
          "[semantic][config]") {
  const ConfigDocument doc = ConfigDocument::FromString(
      "policy: mode\n"
      "valid_classes: [Building, Tree]\n"
      "rejected_classes:\n"
      "  - Sky\n"
      "  - Spaceship\n",
      "gates/bad.yaml");
  REQUIRE_THROWS_AS(ReadGateOptions(doc), InputError);
  REQUIRE_THROWS_WITH(ReadGateOptions(doc),
                      Catch::Contains("gates/bad.yaml:5") &&
                          Catch::Contains("rejected_classes[1]") &&
                          Catch::Contains("Spaceship"));
}

TEST_CASE("Gate options: class names go through ParseSemanticClass", "[semantic][config]") {
  const ConfigDocument doc = ConfigDocument::FromString(
      "valid_classes: [building, pole, road marking, pavement, sign_symbol, tree, fence]\n"
      "rejected_classes: [Sky, Pedestrian, Car, Bicyclist, ROAD]\n",
      "gates/aliases.yaml");
  const SemanticGate gate(ReadGateOptions(doc));
  CHECK(gate.IsValid(C::kRoadMarking));
  CHECK_FALSE(gate.IsValid(C::kVehicle));
  CHECK_FALSE(gate.IsValid(C::kBike));
}

TEST_CASE("Gate options: every class must be named exactly once", "[semantic][config]") {
  const auto read = [](const std::string& text) {
    return ReadGateOptions(ConfigDocument::FromString(text, "gates/x.yaml"));
  };
  CHECK_THROWS_WITH(read("valid_classes: [Building]\nrejected_classes: [Sky]\n"),
                    Catch::Contains("missing") && Catch::Contains("Pole"));
  CHECK_THROWS_WITH(
      read("valid_classes: [Building, Pole, RoadMarking, Road, Pavement, Tree, SignSymbol, "
           "Fence, Sky]\nrejected_classes: [Sky, Vehicle, Pedestrian, Bike]\n"),
      Catch::Contains("rejected_classes[0]") && Catch::Contains("already named"));
  CHECK_THROWS_WITH(read("policy: majority\n"), Catch::Contains("gates/x.yaml:1") &&
                                                    Catch::Contains("majority"));
  CHECK_THROWS_WITH(read("bayes: {confusion: {Vehicle: {Spaceship: 1}}}\n"),
                    Catch::Contains("gates/x.yaml:1") && Catch::Contains("Spaceship"));
  CHECK_THROWS_WITH(read("bayes: {threshold: 1.0}\n"), Catch::Contains("bayes.threshold"));
  CHECK_THROWS_WITH(read("min_observations: 0\n"), Catch::Contains("min_observations"));
}

TEST_CASE("Gate options: the effective config reads back identically", "[semantic][config]") {
  GateOptions o = LoadGateOptions(SourceDir() / "configs/gates/mapping.yaml",
                                  {ParseConfigOverride("policy=bayes"),
                                   ParseConfigOverride("bayes.confusion.Vehicle.Building=0.4")});
  CHECK(o.policy == GatePolicy::kBayes);
  CHECK(o.bayes.confusion.row[LabelIndex(C::kVehicle)].weight[LabelIndex(C::kBuilding)] == 0.4);
  const std::string yaml = EffectiveConfigYaml(o);
  const GateOptions back = ReadGateOptions(ConfigDocument::FromString(yaml, "effective"));
  CHECK(EffectiveConfigYaml(back) == yaml);
}

}  // namespace
}  // namespace semnav
