#include "sim/sensors/euroc_format.h"

#include <charconv>
#include <sstream>

#include "nav/core/errors.h"

namespace semnav::sim {

std::string FormatDouble(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  SEMNAV_CHECK(result.ec == std::errc());
  return std::string(buffer, result.ptr);
}

namespace {

void Append(std::string& line, double v) {
  line += ',';
  line += FormatDouble(v);
}

void Append(std::string& line, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) Append(line, v[i]);
}

}  // namespace

std::string EurocImuCsvHeader() {
  return "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";
}

std::string EurocImuCsvLine(const ImuSample& sample) {
  std::string line = std::to_string(sample.t_ns);
  Append(line, sample.gyro_rad_s);
  Append(line, sample.accel_m_s2);
  return line;
}

std::string KalibrImuSensorYaml(const ImuNoiseOptions& noise, double rate_hz) {
  std::ostringstream os;
  os << "# semnav simulated IMU (" << noise.description << "); noise model: docs/imu_noise.md\n"
     << "sensor_type: imu\n"
     << "comment: \"semnav " << noise.description << "\"\n"
     << "T_BS:\n"
     << "  cols: 4\n"
     << "  rows: 4\n"
     << "  data: [1.0, 0.0, 0.0, 0.0,\n"
     << "         0.0, 1.0, 0.0, 0.0,\n"
     << "         0.0, 0.0, 1.0, 0.0,\n"
     << "         0.0, 0.0, 0.0, 1.0]\n"
     << "rate_hz: " << FormatDouble(rate_hz) << "\n"
     << "update_rate: " << FormatDouble(rate_hz) << "\n"
     << "# continuous-time noise (Kalibr units)\n"
     << "gyroscope_noise_density: " << FormatDouble(noise.gyroscope.noise_density)
     << "     # [rad/s/sqrt(Hz)]\n"
     << "gyroscope_random_walk: " << FormatDouble(noise.gyroscope.KalibrRandomWalk())
     << "       # [rad/s^2/sqrt(Hz)]\n"
     << "accelerometer_noise_density: " << FormatDouble(noise.accelerometer.noise_density)
     << " # [m/s^2/sqrt(Hz)]\n"
     << "accelerometer_random_walk: " << FormatDouble(noise.accelerometer.KalibrRandomWalk())
     << "   # [m/s^3/sqrt(Hz)]\n";
  return os.str();
}

std::string GpsCsvHeader() {
  return "#timestamp [ns],lat [deg],lon [deg],h [m],cov_ee [m^2],cov_en [m^2],cov_eu [m^2],"
         "cov_ne [m^2],cov_nn [m^2],cov_nu [m^2],cov_ue [m^2],cov_un [m^2],cov_uu [m^2],"
         "fix_type";
}

std::string GpsCsvLine(const GpsFix& fix) {
  std::string line = std::to_string(fix.t_ns);
  Append(line, fix.lat_deg);
  Append(line, fix.lon_deg);
  Append(line, fix.h_m);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Append(line, fix.cov_enu_m2(r, c));
  }
  line += ',';
  line += std::to_string(static_cast<int>(fix.fix_type));
  return line;
}

std::string WheelCsvHeader() { return "#timestamp [ns],speed [m s^-1]"; }

std::string WheelCsvLine(const WheelSpeedSample& sample) {
  std::string line = std::to_string(sample.t_ns);
  Append(line, sample.speed_m_s);
  return line;
}

std::string WheelSensorYaml(const WheelOdometerOptions& options) {
  std::ostringstream os;
  os << "# semnav simulated wheel odometer; model: sim/sensors/wheel_odometer.h\n"
     << "sensor_type: wheel_odometer\n"
     << "comment: \"semnav wheel speed: signed forward speed of the body origin along body x, "
        "(1 + scale error) * truth + white noise, rounded to resolution_m_s\"\n"
     << "rate_hz: " << FormatDouble(options.rate_hz) << "\n"
     << "noise_sigma_m_s: " << FormatDouble(options.noise_sigma_m_s)
     << "  # [m/s] white, per sample\n"
     << "scale_factor_sigma: " << FormatDouble(options.scale_factor_sigma)
     << "  # [-] std of the scale-factor error\n"
     << "resolution_m_s: " << FormatDouble(options.resolution_m_s)
     << "  # [m/s] quantisation step, 0: none\n";
  return os.str();
}

}  // namespace semnav::sim
