#include "nav/mapping/mapping_options.h"

#include <string>

#include "nav/core/errors.h"

namespace semnav {

void MappingOptions::Validate() const {
  try {
    odometry.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("mapping options: odometry: ") + e.what());
  }
  try {
    gate.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("mapping options: gate: ") + e.what());
  }
  if (!(selection.min_depth_m < selection.max_depth_m)) {
    throw InputError("mapping options: selection.min_depth_m (" +
                     std::to_string(selection.min_depth_m) +
                     ") must be below selection.max_depth_m (" +
                     std::to_string(selection.max_depth_m) + ")");
  }
}

MappingOptions ReadMappingOptions(const ConfigDocument& doc) {
  // Gate class names first, so a typo is reported with its file and line.
  if (doc.root().IsMap()) {
    const YAML::Node selection_gate = doc.root()["gate"];
    if (selection_gate.IsDefined() && !selection_gate.IsNull()) ReadGateOptions(doc, selection_gate, "gate");
    const YAML::Node odometry = doc.root()["odometry"];
    if (odometry.IsDefined() && odometry.IsMap()) {
      const YAML::Node gate = odometry["gate"];
      if (gate.IsDefined() && !gate.IsNull()) ReadGateOptions(doc, gate, "odometry.gate");
    }
  }
  return ReadOptions<MappingOptions>(doc);
}

MappingOptions LoadMappingOptions(const std::filesystem::path& path,
                                  const std::vector<ConfigOverride>& overrides) {
  ConfigDocument doc = ConfigDocument::FromFile(path);
  doc.ApplyOverrides(overrides);
  return ReadMappingOptions(doc);
}

}  // namespace semnav
