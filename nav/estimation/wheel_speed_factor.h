#pragma once
// Wheel-odometer velocity factor for a ground vehicle: the measured forward speed plus the
// non-holonomic constraint (no sideways or vertical motion of the body origin), the way
// "VINS on Wheels" (Wu, Guo, Roumeliotis, ICRA 2017) makes scale and accelerometer bias
// observable for monocular visual-inertial odometry at constant velocity.
//
// Parameter blocks: pose (7, manifolds.h layout) and velocity in world (3). With the body
// velocity v_b = R_wb^T v_w and the measured speed s [m/s] at the keyframe time:
//   r = diag(1/sigma_forward, 1/sigma_lateral, 1/sigma_vertical) (v_b - (s, 0, 0))
// The odometer measures the body origin (the IMU, sim/sensors/wheel_odometer.h); a lever arm
// would add omega x r, which is not modelled. Jacobians by automatic differentiation;
// analytic form in docs/preintegration.md s6.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <optional>
#include <vector>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/core/errors.h"
#include "nav/core/measurements.h"

namespace semnav {

class WheelSpeedFactor {
 public:
  /// `sigmas_m_s`: forward, lateral, vertical standard deviations [m/s], each > 0 (callers
  /// validate; InternalError otherwise).
  WheelSpeedFactor(double speed_m_s, const Eigen::Vector3d& sigmas_m_s)
      : speed_(speed_m_s), inverse_sigmas_(sigmas_m_s.cwiseInverse()) {
    SEMNAV_CHECK(sigmas_m_s.minCoeff() > 0.0 && std::isfinite(speed_m_s));
  }

  static ceres::CostFunction* Create(double speed_m_s, const Eigen::Vector3d& sigmas_m_s) {
    return new ceres::AutoDiffCostFunction<WheelSpeedFactor, 3, 7, 3>(
        new WheelSpeedFactor(speed_m_s, sigmas_m_s));
  }

  template <typename T>
  bool operator()(const T* pose, const T* v_world, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Eigen::Quaternion<T>> q_wb(pose + 3);
    const Vec3 v_body = q_wb.conjugate() * Eigen::Map<const Vec3>(v_world);
    Eigen::Map<Vec3> out(residual);
    out = (v_body - Vec3(T(speed_), T(0), T(0))).cwiseProduct(inverse_sigmas_.cast<T>());
    return true;
  }

 private:
  double speed_;
  Eigen::Vector3d inverse_sigmas_;
};

/// The odometer speed holding at t_ns [m/s]: the newest sample at or before t_ns (a causal
/// zero-order hold, as the IMU's in the smoother) when it is at most max_offset_ns old,
/// nullopt otherwise (an odometer dropout). `samples` in increasing time. The hold's error is
/// at most the vehicle's acceleration times the sample spacing (1.2 m/s^2 x 20 ms = 0.024
/// m/s at 50 Hz), below WheelSpeedOptions::forward_sigma_m_s.
inline std::optional<double> WheelSpeedAt(const std::vector<WheelSpeedSample>& samples,
                                          std::int64_t t_ns, std::int64_t max_offset_ns) {
  const auto after = std::upper_bound(
      samples.begin(), samples.end(), t_ns,
      [](std::int64_t t, const WheelSpeedSample& s) { return t < s.t_ns; });
  if (after == samples.begin()) return std::nullopt;
  const WheelSpeedSample& held = *std::prev(after);
  if (t_ns - held.t_ns > max_offset_ns) return std::nullopt;
  return held.speed_m_s;
}

}  // namespace semnav
