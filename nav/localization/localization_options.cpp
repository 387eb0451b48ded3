#include "nav/localization/localization_options.h"

#include <string>

#include "nav/core/errors.h"

namespace semnav {

void MapMatchingOptions::Validate() const {
  const auto fail = [](const std::string& what) {
    throw InputError("localization options: matching: " + what);
  };
  if (!(min_depth_m < max_depth_m)) {
    fail("min_depth_m (" + std::to_string(min_depth_m) + ") must be below max_depth_m (" +
         std::to_string(max_depth_m) + ")");
  }
  if (!(min_search_radius_px <= max_search_radius_px)) {
    fail("min_search_radius_px (" + std::to_string(min_search_radius_px) +
         ") must not exceed max_search_radius_px (" + std::to_string(max_search_radius_px) + ")");
  }
  if (!(position_sigma_m <= max_position_sigma_m)) {
    fail("position_sigma_m must not exceed max_position_sigma_m");
  }
  if (!(rotation_sigma_rad <= max_rotation_sigma_rad)) {
    fail("rotation_sigma_rad must not exceed max_rotation_sigma_rad");
  }
  try {
    orb.Validate();
  } catch (const InputError& e) {
    fail(std::string("orb: ") + e.what());
  }
}

void LocalizationOptions::Validate() const {
  odometry.Validate();
  try {
    gate.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("localization options: gate: ") + e.what());
  }
  matching.Validate();
}

OdometryOptions LocalizationOdometryDefaults() {
  OdometryOptions o;
  o.estimation.max_iterations = 30;
  return o;
}

LocalizationOptions ReadLocalizationOptions(const ConfigDocument& doc) {
  CheckGateNodes(doc, {"gate", "odometry.gate"});
  return ReadOptions<LocalizationOptions>(doc);
}

LocalizationOptions LoadLocalizationOptions(const std::filesystem::path& path,
                                            const std::vector<ConfigOverride>& overrides) {
  ConfigDocument doc = ConfigDocument::FromFile(path);
  doc.ApplyOverrides(overrides);
  return ReadLocalizationOptions(doc);
}

}  // namespace semnav
