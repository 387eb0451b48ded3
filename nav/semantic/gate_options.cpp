#include "nav/semantic/gate_options.h"

#include <algorithm>
#include <optional>

#include "nav/core/errors.h"

namespace semnav {

std::span<const EnumName<GatePolicy>> EnumNames(GatePolicy) {
  static constexpr std::array<EnumName<GatePolicy>, 3> kNames = {{
      {GatePolicy::kOff, "off"},
      {GatePolicy::kMode, "mode"},
      {GatePolicy::kBayes, "bayes"},
  }};
  return kNames;
}

std::span<const EnumName<GatePerspective>> EnumNames(GatePerspective) {
  static constexpr std::array<EnumName<GatePerspective>, 3> kNames = {{
      {GatePerspective::kTracking, "tracking"},
      {GatePerspective::kMapping, "mapping"},
      {GatePerspective::kNavigation, "navigation"},
  }};
  return kNames;
}

GateOptions PaperGateOptions(GatePerspective perspective) {
  GateOptions g;  // the tracking perspective's class sets
  g.perspective = perspective;
  if (perspective != GatePerspective::kTracking) {
    g.valid_classes = {"Pole", "RoadMarking", "Pavement", "SignSymbol", "Tree", "Building", "Fence"};
    g.rejected_classes = {"Sky", "Pedestrian", "Vehicle", "Bike", "Road"};
  }
  return g;
}

void GateOptions::Validate() const {
  std::array<std::string, kNumSemanticClasses> seen_in;
  const auto check_list = [&](const std::vector<std::string>& names, const char* field) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string where = std::string(field) + "[" + std::to_string(k) + "]";
      const std::optional<SemanticClass> c = TryParseSemanticClass(names[k]);
      if (!c || *c == SemanticClass::kVoid) {
        throw InputError("gate options: " + where + ": unknown semantic class '" + names[k] +
                         "'");
      }
      std::string& previous = seen_in[LabelIndex(*c)];
      if (!previous.empty()) {
        throw InputError("gate options: " + where + ": class " + std::string(Name(*c)) +
                         " is already named in " + previous);
      }
      previous = where;
    }
  };
  check_list(valid_classes, "valid_classes");
  check_list(rejected_classes, "rejected_classes");
  std::string missing;
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    if (seen_in[i].empty()) {
      missing += (missing.empty() ? "" : ", ") + std::string(Name(kAllSemanticClasses[i]));
    }
  }
  if (!missing.empty()) {
    throw InputError("gate options: valid_classes/rejected_classes: every class must be "
                     "named exactly once; missing: " + missing);
  }
}

std::array<bool, kNumSemanticClasses> GateOptions::ValidMask() const {
  std::array<bool, kNumSemanticClasses> valid{};
  for (const std::string& name : valid_classes) valid[LabelIndex(ParseSemanticClass(name))] = true;
  return valid;
}

GateOptions ReadGateOptions(const ConfigDocument& doc, const YAML::Node& node,
                            const std::string& key_path) {
  const ConfigReader where(doc, node, key_path);
  if (node.IsMap()) {
    for (const char* field : {"valid_classes", "rejected_classes"}) {
      const YAML::Node list = node[field];
      if (!list.IsDefined() || !list.IsSequence()) continue;  // the reader reports the type
      const std::string path = (key_path.empty() ? "" : key_path + ".") + field;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const YAML::Node item = list[k];
        const std::string item_path = path + "[" + std::to_string(k) + "]";
        if (!item.IsScalar()) throw InputError(where.Where(item, item_path) + ": expected a class name");
        const std::optional<SemanticClass> c = TryParseSemanticClass(item.Scalar());
        if (!c || *c == SemanticClass::kVoid) {
          std::string valid;
          for (SemanticClass v : kAllSemanticClasses) {
            valid += (valid.empty() ? "" : ", ") + std::string(Name(v));
          }
          throw InputError(where.Where(item, item_path) + ": unknown semantic class '" +
                           item.Scalar() + "' (valid: " + valid + ")");
        }
      }
    }
  }
  GateOptions options;
  if (node.IsScalar() || node.IsSequence()) {
    throw InputError(where.Where(node, key_path.empty() ? "<root>" : key_path) +
                     ": expected a mapping of gate options");
  }
  ConfigReader reader(doc, node, key_path);
  options.Map(reader);
  reader.CheckAllUsed();
  try {
    options.Validate();
  } catch (const InputError& e) {
    throw InputError(doc.source() + ": " + e.what());
  }
  return options;
}

void CheckGateNodes(const ConfigDocument& doc, std::initializer_list<std::string_view> key_paths) {
  for (const std::string_view path : key_paths) {
    // Node::reset rebinds (operator= would assign into the document); a missing key gives an
    // undefined node, which reset refuses, so the walk stops there.
    YAML::Node node;
    node.reset(doc.root());
    bool found = true;
    for (std::size_t start = 0; found && start <= path.size();) {
      const std::size_t dot = std::min(path.find('.', start), path.size());
      const YAML::Node& parent = node;
      const YAML::Node child =
          parent.IsDefined() && parent.IsMap() ? parent[std::string(path.substr(start, dot - start))] : YAML::Node();
      found = child.IsDefined() && !child.IsNull();
      if (found) node.reset(child);
      start = dot + 1;
    }
    if (found) ReadGateOptions(doc, node, std::string(path));
  }
}

GateOptions ReadGateOptions(const ConfigDocument& doc) {
  return ReadGateOptions(doc, doc.root(), "");
}

GateOptions LoadGateOptions(const std::filesystem::path& path,
                            const std::vector<ConfigOverride>& overrides) {
  ConfigDocument doc = ConfigDocument::FromFile(path);
  doc.ApplyOverrides(overrides);
  return ReadGateOptions(doc);
}

}  // namespace semnav
