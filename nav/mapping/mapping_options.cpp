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
  CheckGateNodes(doc, {"gate", "odometry.gate"});
  return ReadOptions<MappingOptions>(doc);
}

MappingOptions LoadMappingOptions(const std::filesystem::path& path,
                                  const std::vector<ConfigOverride>& overrides) {
  ConfigDocument doc = ConfigDocument::FromFile(path);
  doc.ApplyOverrides(overrides);
  return ReadMappingOptions(doc);
}

}  // namespace semnav
