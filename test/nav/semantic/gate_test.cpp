#include "nav/semantic/gate.h"

#include <catch2/catch.hpp>

#include "nav/core/random.h"

namespace semnav {
namespace {

using C = SemanticClass;

LabelHistogram Histogram(std::initializer_list<std::pair<C, int>> counts, int void_count = 0) {
  LabelHistogram h;
  for (const auto& [c, n] : counts) h.counts[LabelIndex(c)] = n;
  h.void_count = void_count;
  return h;
}

GateOptions MappingOptions(GatePolicy policy) {
  GateOptions o = PaperGateOptions(GatePerspective::kMapping);
  o.policy = policy;
  return o;
}

TEST_CASE("SemanticGate mode: the mode's class decides", "[semantic][gate]") {
  const SemanticGate gate(MappingOptions(GatePolicy::kMode));
  const GateVerdict building = gate.Decide(Histogram({{C::kBuilding, 5}, {C::kVehicle, 2}}));
  CHECK(building.decision == GateDecision::kAccept);
  CHECK(building.semantic_class == C::kBuilding);
  CHECK(building.Usable());
  const GateVerdict car = gate.Decide(Histogram({{C::kBuilding, 2}, {C::kVehicle, 5}}));
  CHECK(car.decision == GateDecision::kReject);
  CHECK(car.semantic_class == C::kVehicle);
  CHECK_FALSE(car.Usable());
  // Road is valid for tracking but not for mapping.
  CHECK(gate.Decide(Histogram({{C::kRoad, 4}})).decision == GateDecision::kReject);
  // Void observations never vote.
  CHECK(gate.Decide(Histogram({{C::kTree, 3}, {C::kSky, 1}}, 50)).decision ==
        GateDecision::kAccept);
}

TEST_CASE("SemanticGate mode: ties with an invalid class reject, deterministically",
          "[semantic][gate]") {
  const SemanticGate gate(MappingOptions(GatePolicy::kMode));
  const GateVerdict tie = gate.Decide(Histogram({{C::kBuilding, 4}, {C::kVehicle, 4}}));
  CHECK(tie.decision == GateDecision::kReject);
  CHECK(tie.semantic_class == C::kVehicle);
  // Two invalid tied classes: the lower index (Sky = 0) is reported.
  const GateVerdict two = gate.Decide(
      Histogram({{C::kBuilding, 4}, {C::kBike, 4}, {C::kSky, 4}}));
  CHECK(two.decision == GateDecision::kReject);
  CHECK(two.semantic_class == C::kSky);
  // All tied classes valid: accept, lowest index (Building = 1 before Tree = 6).
  const GateVerdict valid_tie = gate.Decide(Histogram({{C::kTree, 3}, {C::kBuilding, 3}}));
  CHECK(valid_tie.decision == GateDecision::kAccept);
  CHECK(valid_tie.semantic_class == C::kBuilding);
}

TEST_CASE("SemanticGate: undecided below min_observations, off accepts at once",
          "[semantic][gate]") {
  GateOptions o = MappingOptions(GatePolicy::kMode);
  o.min_observations = 4;
  const SemanticGate mode(o);
  CHECK(mode.Decide(Histogram({{C::kVehicle, 3}}, 10)).decision == GateDecision::kUndecided);
  CHECK(mode.Decide(Histogram({{C::kVehicle, 4}})).decision == GateDecision::kReject);
  CHECK(mode.Decide(Histogram({{C::kBuilding, 2}, {C::kTree, 2}})).decision ==
        GateDecision::kAccept);
  o.policy = GatePolicy::kBayes;
  CHECK(SemanticGate(o).Decide(Histogram({{C::kBuilding, 3}})).decision ==
        GateDecision::kUndecided);
  o.policy = GatePolicy::kOff;
  const SemanticGate off(o);
  CHECK(off.Decide(LabelHistogram{}).decision == GateDecision::kAccept);
  CHECK(off.Decide(Histogram({{C::kVehicle, 10}})).decision == GateDecision::kAccept);
}

TEST_CASE("SemanticGate bayes: identity confusion and uniform prior behave like the mode",
          "[semantic][gate]") {
  const SemanticGate mode(MappingOptions(GatePolicy::kMode));
  const SemanticGate bayes(MappingOptions(GatePolicy::kBayes));  // defaults: identity, uniform
  RandomStream stream(7, "test/gate_histograms");
  int compared = 0, accepted = 0;
  for (int k = 0; k < 2000; ++k) {
    RandomSequence r = stream.At(k);
    LabelHistogram h;
    const int n = 3 + static_cast<int>(r.UniformInt(20));
    // Draws concentrated on a few classes so that both verdicts occur often.
    const int a = static_cast<int>(r.UniformInt(kNumSemanticClasses));
    const int b = static_cast<int>(r.UniformInt(kNumSemanticClasses));
    for (int i = 0; i < n; ++i) {
      const double u = r.Uniform();
      h.counts[u < 0.45 ? a : u < 0.9 ? b : static_cast<int>(r.UniformInt(12))] += 1;
    }
    const int best = *std::max_element(h.counts.begin(), h.counts.end());
    if (std::count(h.counts.begin(), h.counts.end(), best) != 1) continue;  // unique mode only
    const GateVerdict vm = mode.Decide(h), vb = bayes.Decide(h);
    CHECK(vb.decision == vm.decision);
    CHECK(vb.semantic_class == vm.semantic_class);
    ++compared;
    accepted += vm.Usable();
  }
  CHECK(compared > 1000);
  CHECK(accepted > 200);
  CHECK(compared - accepted > 200);
}

GateOptions VehicleLooksLikeBuilding() {
  GateOptions o = MappingOptions(GatePolicy::kBayes);
  // The network labels true vehicles as Building half of the time, but rarely labels a true
  // building as Vehicle.
  o.bayes.confusion.row[LabelIndex(C::kVehicle)].weight[LabelIndex(C::kVehicle)] = 0.5;
  o.bayes.confusion.row[LabelIndex(C::kVehicle)].weight[LabelIndex(C::kBuilding)] = 0.5;
  o.bayes.confusion.row[LabelIndex(C::kBuilding)].weight[LabelIndex(C::kBuilding)] = 0.97;
  o.bayes.confusion.row[LabelIndex(C::kBuilding)].weight[LabelIndex(C::kVehicle)] = 0.03;
  return o;
}

TEST_CASE("SemanticGate bayes: a Vehicle->Building confusion rejects what the mode accepts",
          "[semantic][gate]") {
  const LabelHistogram counts = Histogram({{C::kBuilding, 6}, {C::kVehicle, 4}});
  CHECK(SemanticGate(MappingOptions(GatePolicy::kMode)).Decide(counts).Usable());

  const SemanticGate bayes(VehicleLooksLikeBuilding());  // uniform prior
  const GateVerdict v = bayes.Decide(counts);
  CHECK(v.decision == GateDecision::kReject);
  CHECK(v.semantic_class == C::kVehicle);
  CHECK(v.p_valid < 0.01);
  // Pure Building observations are still accepted: the confusion only explains mixtures.
  CHECK(bayes.Decide(Histogram({{C::kBuilding, 10}})).Usable());
  // The posterior is normalised.
  double sum = 0.0;
  for (double l : bayes.LogPosterior(counts)) sum += std::exp(l);
  CHECK(sum == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("SemanticGate bayes: a prior that makes vehicles rare accepts the same counts",
          "[semantic][gate]") {
  GateOptions o = VehicleLooksLikeBuilding();
  o.bayes.prior.weight.fill(1.0);
  o.bayes.prior.weight[LabelIndex(C::kVehicle)] = 1e-6;
  const GateVerdict v = SemanticGate(o).Decide(Histogram({{C::kBuilding, 6}, {C::kVehicle, 4}}));
  CHECK(v.decision == GateDecision::kAccept);
  CHECK(v.semantic_class == C::kBuilding);
  CHECK(v.p_valid > 0.5);
  // ...and the threshold is honoured: demanding near-certainty rejects it again.
  o.bayes.threshold = 1.0 - 1e-12;
  CHECK_FALSE(SemanticGate(o).Decide(Histogram({{C::kBuilding, 6}, {C::kVehicle, 4}})).Usable());
}

}  // namespace
}  // namespace semnav
