#pragma once
// Sensor measurements as `nav` consumes them, simulated or from a real vehicle's log.
// Frames and units are in the field names (ARCHITECTURE.md s3).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "nav/core/image.h"

namespace semnav {

/// One IMU sample in the body/IMU frame (x forward, y left, z up): angular rate and specific
/// force (what an accelerometer senses: acceleration minus gravity), as EuRoC imu0 columns.
struct ImuSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

enum class GpsFixType : std::uint8_t {
  kNone = 0,      // no fix (outage): position fields are meaningless
  kSingle = 1,    // standalone (m-level)
  kDgps = 2,      // differential code (sub-m)
  kRtkFloat = 4,  // RTK float (dm-level)
  kRtkFixed = 5,  // RTK fixed (cm-level)
};

/// One GNSS fix of the antenna: geodetic on WGS84 with the covariance of the local ENU
/// position error at the fix (m^2).
struct GpsFix {
  std::int64_t t_ns = 0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;  // ellipsoidal height
  Eigen::Matrix3d cov_enu_m2 = Eigen::Matrix3d::Identity();
  GpsFixType fix_type = GpsFixType::kSingle;
};

/// One wheel-odometer reading (a car's CAN wheel-speed message): the signed forward speed of
/// the body origin along body x [m/s], with the odometer's scale-factor error and noise.
/// Drive file mav0/wheel0/data.csv: `#timestamp [ns],speed [m s^-1]`.
struct WheelSpeedSample {
  std::int64_t t_ns = 0;
  double speed_m_s = 0.0;
};

/// One camera frame: 8-bit grayscale, plus (when a segmentation is available) the predicted
/// label image with class indices 0..11 and 255 for void (SemanticClass).
struct CameraFrame {
  std::int64_t t_ns = 0;
  Image8 image;
  std::optional<Image8> labels;
};

/// A time-ordered stream element fed to `nav`.
using SensorEvent = std::variant<ImuSample, GpsFix, WheelSpeedSample, CameraFrame>;

/// Timestamp of any event [ns].
inline std::int64_t TimeOf(const SensorEvent& event) {
  return std::visit([](const auto& e) { return e.t_ns; }, event);
}

/// Sorts events by time; at equal stamps IMU comes first, then GPS, then wheel speed, then
/// camera, so a frame sees the other sensors' data up to and including its own timestamp.
/// Stable otherwise.
inline void SortEvents(std::vector<SensorEvent>& events) {
  std::stable_sort(events.begin(), events.end(), [](const SensorEvent& a, const SensorEvent& b) {
    const std::int64_t ta = TimeOf(a), tb = TimeOf(b);
    if (ta != tb) return ta < tb;
    return a.index() < b.index();
  });
}

/// Streams two time-ordered sample lists (IMU and wheel odometer, each with increasing stamps)
/// in merged time order, IMU first at equal stamps (as SortEvents), for consumers that feed
/// them between camera frames. Keeps references: the lists must outlive it.
class ImuWheelMerger {
 public:
  ImuWheelMerger(const std::vector<ImuSample>& imu, const std::vector<WheelSpeedSample>& wheel)
      : imu_(imu), wheel_(wheel) {}

  /// Calls add(sample) for every not yet streamed sample with stamp <= t_ns, in time order.
  template <typename Add>
  void Until(std::int64_t t_ns, Add&& add) {
    while (true) {
      const bool imu = next_imu_ < imu_.size() && imu_[next_imu_].t_ns <= t_ns;
      const bool wheel = next_wheel_ < wheel_.size() && wheel_[next_wheel_].t_ns <= t_ns;
      if (imu && (!wheel || imu_[next_imu_].t_ns <= wheel_[next_wheel_].t_ns)) {
        add(imu_[next_imu_++]);
      } else if (wheel) {
        add(wheel_[next_wheel_++]);
      } else {
        return;
      }
    }
  }
  /// Everything left.
  template <typename Add>
  void Rest(Add&& add) {
    Until(std::numeric_limits<std::int64_t>::max(), std::forward<Add>(add));
  }

 private:
  const std::vector<ImuSample>& imu_;
  const std::vector<WheelSpeedSample>& wheel_;
  std::size_t next_imu_ = 0, next_wheel_ = 0;
};

}  // namespace semnav
