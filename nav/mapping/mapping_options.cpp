#include "nav/mapping/mapping_options.h"

#include <string>

#include "nav/core/errors.h"

namespace semnav {

MappingOptions::MappingOptions() {
  // configs/gates/mapping.yaml: the classes Murali et al. 2017 s III-D found useful for maps.
  odometry.gate.perspective = GatePerspective::kMapping;
  odometry.gate.policy = GatePolicy::kMode;
  odometry.gate.min_observations = 3;
  odometry.gate.valid_classes = {"Pole", "RoadMarking", "Pavement", "SignSymbol",
                                 "Tree", "Building",    "Fence"};
  odometry.gate.rejected_classes = {"Sky", "Pedestrian", "Vehicle", "Bike", "Road"};
}

void MappingOptions::Validate() const {
  try {
    odometry.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("mapping options: odometry: ") + e.what());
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
