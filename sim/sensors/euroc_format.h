#pragma once
// Text formats of the drive folder's sensor files (ARCHITECTURE.md s5, EuRoC/ASL layout):
// imu0/data.csv, imu0/sensor.yaml (Kalibr noise keys), gps0/data.csv, wheel0/data.csv and
// wheel0/sensor.yaml (the ground truth
// is nav/core's FormatEurocStates). Numbers are written in the shortest form that reads
// back to the same double (std::to_chars), so files are lossless and byte-stable.
// Lines carry no trailing newline; headers start with '#'.

#include <string>

#include <Eigen/Core>

#include "nav/core/measurements.h"
#include "sim/sensors/imu.h"
#include "sim/sensors/wheel_odometer.h"

namespace semnav::sim {

/// Shortest round-trip decimal form of a double ("0.1", "1e-05", "-3.25").
std::string FormatDouble(double value);

/// `#timestamp [ns],w_RS_S_x [rad s^-1],...,a_RS_S_z [m s^-2]` (EuRoC imu0).
std::string EurocImuCsvHeader();
/// One imu0/data.csv line: t_ns, gyro xyz [rad/s], accel xyz [m/s^2].
std::string EurocImuCsvLine(const ImuSample& sample);

/// imu0/sensor.yaml text: EuRoC keys (sensor_type, comment, T_BS, rate_hz) and Kalibr's noise
/// keys (gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density,
/// accelerometer_random_walk, update_rate). The IMU is the body frame: T_BS = identity.
/// Random walks follow ImuSensorNoise::KalibrRandomWalk (Gauss-Markov given as its driving
/// noise density). No `%YAML:1.0` line, as in EuRoC's files (yaml-cpp and Python read it).
std::string KalibrImuSensorYaml(const ImuNoiseOptions& noise, double rate_hz);

/// `#timestamp [ns],lat [deg],lon [deg],h [m],cov_ee [m^2],...,cov_uu [m^2],fix_type`.
std::string GpsCsvHeader();
/// One gps0/data.csv line: t_ns, lat, lon, h, the 9 ENU covariance entries row-major, and
/// the numeric fix type (GpsFixType: 0 none, 1 single, 2 dgps, 4 rtk float, 5 rtk fixed).
std::string GpsCsvLine(const GpsFix& fix);

/// `#timestamp [ns],speed [m s^-1]` (wheel0/data.csv).
std::string WheelCsvHeader();
/// One wheel0/data.csv line: t_ns, then the signed forward speed along body x [m/s] in
/// shortest round-trip form ("1403636579758555392,8.25").
std::string WheelCsvLine(const WheelSpeedSample& sample);

/// wheel0/sensor.yaml text: sensor_type (wheel_odometer), comment, and the nominal model a
/// consumer configures its estimator with: rate_hz, noise_sigma_m_s, scale_factor_sigma,
/// resolution_m_s. The drawn scale-factor error is hidden truth and is not written here.
std::string WheelSensorYaml(const WheelOdometerOptions& options);

}  // namespace semnav::sim
