#include "nav/odometry/odometry_options.h"

#include "nav/core/errors.h"
#include "nav/core/geometry.h"

namespace semnav {

void OdometryOptions::Validate() const {
  const auto context = [](const char* node, const auto& validate) {
    try {
      validate();
    } catch (const InputError& e) {
      throw InputError(std::string("odometry options: ") + node + ": " + e.what());
    }
  };
  context("tracking", [&] { tracking.Validate(); });
  context("gate", [&] { gate.Validate(); });
  context("estimation", [&] { estimation.Validate(); });
}

OdometryOptions ReadOdometryOptions(const ConfigDocument& doc) {
  CheckGateNodes(doc, {"gate"});
  return ReadOptions<OdometryOptions>(doc);
}

OdometryOptions LoadOdometryOptions(const std::filesystem::path& path,
                                    const std::vector<ConfigOverride>& overrides) {
  ConfigDocument doc = ConfigDocument::FromFile(path);
  doc.ApplyOverrides(overrides);
  return ReadOdometryOptions(doc);
}

NavState InitialStateFrom(const NavState& reference, const OdometryInitializationOptions& options) {
  NavState s = reference;
  s.world_from_body.translation += options.position_offset_m;
  s.world_from_body.rotation =
      (s.world_from_body.rotation * ExpSO3(options.rotation_offset_rad)).normalized();
  s.v_in_world_m_s += options.velocity_offset_m_s;
  if (options.zero_biases) {
    s.gyro_bias_rad_s.setZero();
    s.accel_bias_m_s2.setZero();
  }
  return s;
}

}  // namespace semnav
