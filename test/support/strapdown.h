#pragma once
// Strapdown integration of IMU samples for tests: RK4 on SO(3) x R3 x R3 with the specific
// force and rate at the step midpoints from cubic (4-point) interpolation of the samples.
// The reference against which simulated IMU streams are checked (the IMU must reproduce the
// trajectory it was derived from).

#include <vector>

#include <Eigen/Geometry>

#include "nav/core/measurements.h"

namespace semnav::test {

struct StrapdownState {
  Eigen::Quaterniond world_from_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // [m]
};

/// States at samples first + 1 .. first + steps, integrating from `initial` at sample
/// `first` with equally spaced samples (period h [s]) and gravity g_world [m/s^2]. Needs
/// samples first - 1 .. first + steps + 1.
inline std::vector<StrapdownState> IntegrateStrapdown(const std::vector<ImuSample>& samples,
                                                      std::size_t first, std::size_t steps,
                                                      double h, const Eigen::Vector3d& g_world,
                                                      const StrapdownState& initial) {
  struct Rate {
    Eigen::Vector4d dq;
    Eigen::Vector3d dv, dp;
  };
  struct State {
    Eigen::Vector4d q;  // w, x, y, z
    Eigen::Vector3d v, p;
  };
  auto quat = [](const Eigen::Vector4d& q) {
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  };
  auto rate = [&](const State& s, const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
    const Eigen::Quaterniond q = quat(s.q);
    const Eigen::Quaterniond dq = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    return Rate{0.5 * Eigen::Vector4d(dq.w(), dq.x(), dq.y(), dq.z()), q * f + g_world, s.v};
  };
  auto step = [](const State& s, const Rate& r, double dt) {
    return State{s.q + dt * r.dq, s.v + dt * r.dv, s.p + dt * r.dp};
  };
  const Eigen::Quaterniond& q0 = initial.world_from_body;
  State x{Eigen::Vector4d(q0.w(), q0.x(), q0.y(), q0.z()), initial.v_world, initial.p_world};
  std::vector<StrapdownState> out;
  out.reserve(steps);
  for (std::size_t i = first; i < first + steps; ++i) {
    const ImuSample &a = samples.at(i - 1), &b = samples.at(i), &c = samples.at(i + 1),
                    &d = samples.at(i + 2);
    const Eigen::Vector3d w_mid =
        (-a.gyro_rad_s + 9.0 * b.gyro_rad_s + 9.0 * c.gyro_rad_s - d.gyro_rad_s) / 16.0;
    const Eigen::Vector3d f_mid =
        (-a.accel_m_s2 + 9.0 * b.accel_m_s2 + 9.0 * c.accel_m_s2 - d.accel_m_s2) / 16.0;
    const Rate k1 = rate(x, b.gyro_rad_s, b.accel_m_s2);
    const Rate k2 = rate(step(x, k1, h / 2), w_mid, f_mid);
    const Rate k3 = rate(step(x, k2, h / 2), w_mid, f_mid);
    const Rate k4 = rate(step(x, k3, h), c.gyro_rad_s, c.accel_m_s2);
    x.q += h / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
    x.q.normalize();
    x.v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
    x.p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    out.push_back({quat(x.q), x.v, x.p});
  }
  return out;
}

}  // namespace semnav::test
