#pragma once
// Options of the semantic gate (nav/semantic), one struct per YAML node. Presets, one per
// perspective of the paper (Murali et al. 2017, s III-C..E), live in configs/gates/:
//
//   perspective: mapping          # tracking | mapping | navigation (recorded in the log)
//   policy: mode                  # off | mode | bayes
//   min_observations: 3           # labelled observations needed before deciding
//   valid_classes: [Pole, RoadMarking, Pavement, SignSymbol, Tree, Building, Fence]
//   rejected_classes: [Sky, Pedestrian, Vehicle, Bike, Road]
//   bayes:                        # used by policy bayes only
//     threshold: 0.5              # c = P(true class valid | counts) > threshold
//     smoothing: 0.01             # mixes every confusion row with uniform
//     prior: {Building: 0.3, ...} # class prior, normalised; absent classes weigh 0 unless
//                                 # every entry is 0 (then uniform)
//     confusion:                  # P(observed j | true i); rows keyed by the true class
//       Vehicle: {Vehicle: 0.6, Building: 0.4}
//
// valid_classes and rejected_classes must together name each of the 12 classes exactly once
// (Validate), so a preset never leaves a class's fate implicit. Class names are parsed with
// ParseSemanticClass (case-insensitive, CamVid aliases such as "Car"); ReadGateOptions reports
// an unknown name with file and line.

#include <array>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/config.h"
#include "nav/core/semantic_class.h"

namespace semnav {

/// How the condition variable c of a landmark is computed from its label counts.
enum class GatePolicy : std::uint8_t {
  kOff,    // baseline: every feature passes, from its first observation
  kMode,   // the paper: c = (mode of the counts is a valid class)
  kBayes,  // beyond the paper: c = P(true class valid | counts, confusion, prior) > threshold
};
std::span<const EnumName<GatePolicy>> EnumNames(GatePolicy);

/// Which of the paper's three uses the gate serves (recorded only; the class sets differ).
enum class GatePerspective : std::uint8_t { kTracking, kMapping, kNavigation };
std::span<const EnumName<GatePerspective>> EnumNames(GatePerspective);

/// One confusion-matrix row: unnormalised weights of P(observed j | true i), keyed by the
/// observed class name. All zero (the default) means "always observed correctly".
struct GateConfusionRow {
  std::array<double, kNumSemanticClasses> weight{};  // indexed by LabelIndex() [-]

  template <typename Io>
  void Map(Io& io) {
    for (int j = 0; j < kNumSemanticClasses; ++j) {
      io(Name(kAllSemanticClasses[j]), weight[j], Bounds::NonNegative());
    }
  }
};

/// The segmentation confusion matrix, rows keyed by the true class (a network's validation
/// matrix, given as configuration: nav never sees the simulator's noise model).
struct GateConfusion {
  std::array<GateConfusionRow, kNumSemanticClasses> row;  // indexed by true LabelIndex()

  template <typename Io>
  void Map(Io& io) {
    for (int i = 0; i < kNumSemanticClasses; ++i) io(Name(kAllSemanticClasses[i]), row[i]);
  }
};

/// A class prior keyed by class name; unnormalised weights. All zero means uniform.
struct GateClassPrior {
  std::array<double, kNumSemanticClasses> weight{};  // indexed by LabelIndex() [-]

  template <typename Io>
  void Map(Io& io) {
    for (int i = 0; i < kNumSemanticClasses; ++i) {
      io(Name(kAllSemanticClasses[i]), weight[i], Bounds::NonNegative());
    }
  }
};

/// Parameters of the bayes policy (docs in gate.h, SemanticGate).
struct BayesGateOptions {
  double threshold = 0.5;    // c = P(valid | counts) > threshold, in [0, 1) [-]
  double smoothing = 0.01;   // each row becomes (1 - s) row + s / 12, in [0, 1) [-]
  GateClassPrior prior;      // class prior (all zero: uniform)
  GateConfusion confusion;   // P(observed | true) rows (all-zero row: identity)

  template <typename Io>
  void Map(Io& io) {
    io("threshold", threshold, Bounds{0.0, 1.0, false, true});
    io("smoothing", smoothing, Bounds{0.0, 1.0, false, true});
    io("prior", prior);
    io("confusion", confusion);
  }
};

/// Everything the semantic gate is configured by (see the file comment).
struct GateOptions {
  GatePerspective perspective = GatePerspective::kTracking;
  GatePolicy policy = GatePolicy::kMode;
  int min_observations = 3;  // labelled (non-void) observations before deciding [-]
  std::vector<std::string> valid_classes = {"Building", "Pole",      "RoadMarking", "Road",
                                            "Pavement", "Tree",      "SignSymbol",  "Fence"};
  std::vector<std::string> rejected_classes = {"Sky", "Vehicle", "Pedestrian", "Bike"};
  BayesGateOptions bayes;

  template <typename Io>
  void Map(Io& io) {
    io("perspective", perspective);
    io("policy", policy);
    io("min_observations", min_observations, Bounds::Closed(1, 1000000));
    io("valid_classes", valid_classes);
    io("rejected_classes", rejected_classes);
    io("bayes", bayes);
  }

  /// Every class named exactly once across valid_classes and rejected_classes, every name a
  /// known class. Throws InputError naming the field and the value.
  void Validate() const;

  /// valid[LabelIndex(c)] is true when class c is valid (requires Validate() to pass).
  std::array<bool, kNumSemanticClasses> ValidMask() const;
};

/// The paper's class sets of one perspective, policy mode (configs/gates/<perspective>.yaml):
/// tracking rejects the non-static and far-away classes (Sky, Vehicle, Pedestrian, Bike; s
/// III-C), mapping and navigation reject Road as well ("the semantic class labels that were
/// rejected for landmark selection were Sky, Pedestrian, Vehicle, Bike, Road", s III-D/E).
GateOptions PaperGateOptions(GatePerspective perspective);

/// Reads the gate options at `node` (key path `key_path`, "" for the document root) of a
/// document: class names are checked first so an unknown one is reported as
/// "file:line: valid_classes[2]: unknown semantic class 'Foo' (...)"; then the Map pattern
/// (unknown keys, bounds) and Validate(). Throws InputError.
GateOptions ReadGateOptions(const ConfigDocument& doc, const YAML::Node& node,
                            const std::string& key_path);

/// ReadGateOptions of every gate node a document has at one of `key_paths` (dotted from the
/// root, e.g. "odometry.gate"; absent or null nodes are skipped), so that a command's config
/// reports an unknown class name with file and line before its Map pattern runs.
void CheckGateNodes(const ConfigDocument& doc, std::initializer_list<std::string_view> key_paths);

/// ReadGateOptions of a whole document.
GateOptions ReadGateOptions(const ConfigDocument& doc);

/// Loads configs/gates/<x>.yaml, applies `--set` overrides and reads it. Throws InputError.
GateOptions LoadGateOptions(const std::filesystem::path& path,
                            const std::vector<ConfigOverride>& overrides = {});

}  // namespace semnav
