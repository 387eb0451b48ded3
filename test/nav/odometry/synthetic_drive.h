#pragma once
// A synthetic drive for odometry tests, built here without the simulator: a car drives a
// circle of radius kRadius at constant speed on a textured ground plane between two textured
// cylindrical walls; a textured box ("vehicle") may drive in the inner lane at another speed.
// Frames are ray-cast per pixel (3x3 supersampled) with world-anchored random-grey cells, so
// every image corner is a fixed 3D point (on the box: fixed in the box's frame). Label images
// give Road for the ground, Building for the walls, Vehicle for the box, Sky elsewhere. The IMU
// is ideal: at constant speed on a circle the body-frame angular rate and specific force are
// constant, so zero-order-hold preintegration of the samples is exact.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/core/camera.h"
#include "nav/core/geometry.h"
#include "nav/core/measurements.h"
#include "nav/core/random.h"
#include "nav/core/semantic_class.h"
#include "nav/core/time.h"
#include "nav/core/trajectory.h"
#include "nav/estimation/nav_state.h"
#include "nav/estimation/smoother.h"

namespace semnav::test {

struct SyntheticDriveOptions {
  double radius_m = 30.0;        // circle of the body origin [m]
  double speed_m_s = 8.0;        // [m/s]
  double duration_s = 6.0;       // [s]
  double camera_rate_hz = 20.0;  // [Hz]
  double imu_rate_hz = 100.0;    // [Hz]
  int width = 320, height = 240; // [px]
  double hfov_deg = 90.0;        // [deg]
  bool vehicle = false;          // a textured box in the inner lane
  double vehicle_speed_m_s = 4.0;   // [m/s] along its own circle
  double vehicle_lead_m = 10.0;     // initial arc distance ahead of the car [m]
  SemanticClass wall_label = SemanticClass::kBuilding;
  // From this time on the walls are labelled wall_label_late (a segmentation that changes
  // its mind about old features) [s]; infinity = never.
  double wall_label_change_s = std::numeric_limits<double>::infinity();
  SemanticClass wall_label_late = SemanticClass::kVehicle;
  SemanticClass ground_label = SemanticClass::kRoad;
  std::uint64_t seed = 7;
};

inline constexpr double kSyntheticGravity = 9.80665;  // [m/s^2]

/// The drive: rig, ideal events and the truth at every camera frame.
struct SyntheticDrive {
  SyntheticDriveOptions options;
  CameraRig rig;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -kSyntheticGravity);
  std::vector<SensorEvent> events;   // IMU and camera, time-ordered
  std::vector<NavState> truth;       // at the camera frames
};

/// Body-frame pose on the circle: body x forward (tangent, counter-clockwise), y left
/// (towards the centre), z up; the body origin 1.0 m above the ground.
inline Rigid3d CirclePose(double radius, double theta, double height) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(theta + M_PI / 2, Eigen::Vector3d::UnitZ()));
  return Rigid3d(q, Eigen::Vector3d(radius * std::cos(theta), radius * std::sin(theta), height));
}

inline double CellGrey(std::uint64_t seed, std::uint64_t surface, std::int64_t i, std::int64_t j) {
  RandomSequence r(seed, surface, static_cast<std::uint64_t>(i) * 1000003ull,
                   static_cast<std::uint64_t>(j));
  return 30.0 + 200.0 * r.Uniform();
}

/// Grey level and label of the first surface a world ray hits at time t.
struct Hit {
  double grey = 0.0;
  SemanticClass label = SemanticClass::kSky;
};

inline Hit CastRay(const SyntheticDriveOptions& o, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir, double t_s) {
  double best = std::numeric_limits<double>::infinity();
  Hit hit;
  hit.grey = 200.0;  // sky
  // Cells large enough that the ground near the horizon is not aliased at 320x240.
  const double cell = 0.8;
  // Ground z = 0.
  if (dir.z() < -1e-9) {
    const double s = -origin.z() / dir.z();
    if (s > 0 && s < best) {
      const Eigen::Vector3d p = origin + s * dir;
      best = s;
      hit.grey = CellGrey(o.seed, 1, std::llround(std::floor(p.x() / cell)),
                          std::llround(std::floor(p.y() / cell)));
      hit.label = o.ground_label;
    }
  }
  // Walls: cylinders about the z axis, 6 m inside and outside the driven circle, 8 m high.
  const double radii[2] = {o.radius_m - 6.0, o.radius_m + 6.0};
  for (int w = 0; w < 2; ++w) {
    const double a = dir.x() * dir.x() + dir.y() * dir.y();
    const double b = 2 * (origin.x() * dir.x() + origin.y() * dir.y());
    const double c = origin.x() * origin.x() + origin.y() * origin.y() - radii[w] * radii[w];
    const double disc = b * b - 4 * a * c;
    if (a < 1e-12 || disc < 0) continue;
    for (double sign : {-1.0, 1.0}) {
      const double s = (-b + sign * std::sqrt(disc)) / (2 * a);
      if (s <= 1e-6 || s >= best) continue;
      const Eigen::Vector3d p = origin + s * dir;
      if (p.z() < 0 || p.z() > 8.0) continue;
      best = s;
      const double arc = radii[w] * std::atan2(p.y(), p.x());
      hit.grey = CellGrey(o.seed, 2 + w, std::llround(std::floor(arc / 0.5)),
                          std::llround(std::floor(p.z() / 0.5)));
      hit.label = t_s >= o.wall_label_change_s ? o.wall_label_late : o.wall_label;
      break;
    }
  }
  if (o.vehicle) {
    // A 6 x 2.2 x 2.5 m box centred in the inner lane (radius - 3 m), heading along it.
    const double rv = o.radius_m - 3.0;
    const double theta_v = (o.vehicle_lead_m + o.vehicle_speed_m_s * t_s) / rv;
    const Rigid3d world_from_vehicle = CirclePose(rv, theta_v, 1.25);
    const Rigid3d vehicle_from_world = world_from_vehicle.Inverse();
    const Eigen::Vector3d ov = vehicle_from_world * origin;
    const Eigen::Vector3d dv = vehicle_from_world.rotation * dir;
    const Eigen::Vector3d half(3.0, 1.1, 1.25);
    double t_near = 0, t_far = std::numeric_limits<double>::infinity();
    int axis = -1;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(dv[k]) < 1e-12) {
        miss = std::abs(ov[k]) > half[k];
        continue;
      }
      double t0 = (-half[k] - ov[k]) / dv[k], t1 = (half[k] - ov[k]) / dv[k];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_near) {
        t_near = t0;
        axis = k;
      }
      t_far = std::min(t_far, t1);
      miss = t_near > t_far;
    }
    if (!miss && axis >= 0 && t_near > 1e-6 && t_near < best) {
      const Eigen::Vector3d p = ov + t_near * dv;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      hit.grey = CellGrey(o.seed, 10 + axis, std::llround(std::floor(p[u] / 0.3)),
                          std::llround(std::floor(p[v] / 0.3)));
      hit.label = SemanticClass::kVehicle;
    }
  }
  return hit;
}

/// Builds the drive (images rendered eagerly; ~0.1 s per second of drive at 320x240).
inline SyntheticDrive MakeSyntheticDrive(const SyntheticDriveOptions& o) {
  SyntheticDrive d;
  d.options = o;
  d.rig.camera = PinholeRadtan::FromHorizontalFov(o.width, o.height, o.hfov_deg);
  // Camera looking forward: cam z = body x, cam x = -body y, cam y = -body z.
  Eigen::Matrix3d body_R_cam;
  body_R_cam.col(0) = Eigen::Vector3d(0, -1, 0);
  body_R_cam.col(1) = Eigen::Vector3d(0, 0, -1);
  body_R_cam.col(2) = Eigen::Vector3d(1, 0, 0);
  d.rig.body_from_cam = Rigid3d(Eigen::Quaterniond(body_R_cam), Eigen::Vector3d(0.4, 0.0, 0.4));
  const double omega = o.speed_m_s / o.radius_m;
  const double height = 1.0;
  const auto state_at = [&](std::int64_t t_ns) {
    const double t = SecondsFromNs(t_ns);
    NavState s;
    s.t_ns = t_ns;
    s.world_from_body = CirclePose(o.radius_m, omega * t, height);
    s.v_in_world_m_s = s.world_from_body.rotation * Eigen::Vector3d(o.speed_m_s, 0, 0);
    return s;
  };
  // Body frame: centripetal acceleration towards the centre (+y), gravity sensed as +z.
  const Eigen::Vector3d gyro(0, 0, omega);
  // The centripetal term rotated back by half a sample's yaw: the rotation the body makes
  // during the hold, so that zero-order-hold integration of the velocity is exact.
  const double half_yaw = 0.5 * omega / o.imu_rate_hz;
  const Eigen::Vector3d accel(-std::sin(half_yaw) * o.speed_m_s * omega,
                              std::cos(half_yaw) * o.speed_m_s * omega, kSyntheticGravity);
  const std::int64_t end_ns = NsFromSeconds(o.duration_s);
  const std::int64_t imu_period = PeriodNs(o.imu_rate_hz);
  const std::int64_t cam_period = PeriodNs(o.camera_rate_hz);
  for (std::int64_t t = 0; t <= end_ns; t += imu_period) {
    d.events.push_back(ImuSample{t, gyro, accel});
  }
  const PinholeRadtan& cam = d.rig.camera;
  for (std::int64_t t = 0; t <= end_ns; t += cam_period) {
    const NavState s = state_at(t);
    d.truth.push_back(s);
    const Rigid3d world_from_cam = s.world_from_body * d.rig.body_from_cam;
    CameraFrame f;
    f.t_ns = t;
    f.image = Image8(o.width, o.height);
    Image8 labels(o.width, o.height);
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        double sum = 0.0;
        for (int sy = 0; sy < 3; ++sy) {
          for (int sx = 0; sx < 3; ++sx) {
            const Eigen::Vector3d ray((x + (sx - 1) / 3.0 - cam.cx) / cam.fx,
                                      (y + (sy - 1) / 3.0 - cam.cy) / cam.fy, 1.0);
            const Hit h = CastRay(o, world_from_cam.translation,
                                  world_from_cam.rotation * ray.normalized(), SecondsFromNs(t));
            sum += h.grey;
          }
        }
        const Eigen::Vector3d centre((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0);
        labels(x, y) = LabelIndex(CastRay(o, world_from_cam.translation,
                                          world_from_cam.rotation * centre.normalized(),
                                          SecondsFromNs(t))
                                      .label);
        f.image(x, y) = static_cast<std::uint8_t>(std::lround(sum / 9.0));
      }
    }
    f.labels = labels;
    d.events.push_back(std::move(f));
  }
  SortEvents(d.events);
  return d;
}

/// The truth as a trajectory of poses at the camera frames.
inline Trajectory TruthPoses(const SyntheticDrive& d) {
  Trajectory t;
  for (const NavState& s : d.truth) t.push_back({s.t_ns, s.world_from_body});
  return t;
}

}  // namespace semnav::test
