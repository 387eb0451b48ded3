#include "nav/core/trajectory.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "nav/core/csv.h"
#include "nav/core/errors.h"
#include "nav/core/time.h"

namespace semnav {
namespace {

// Fixed formats with enough digits to round-trip the values that matter (sub-nm, 1e-12 rad).
void Append(std::string& out, const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  out += buffer;
}

// ",<v>" in the shortest form that reads back to the same double (lossless ground truth).
void AppendExact(std::string& out, double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  out += ',';
  out.append(buffer, r.ptr);
}

Eigen::Quaterniond CheckedQuaternion(const CsvRow& row, std::size_t first_column, double w,
                                     double x, double y, double z) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) < 1e-3)) {
    row.Fail(first_column, "quaternion norm " + std::to_string(norm) + " is not 1");
  }
  return q.normalized();
}

void CheckIncreasing(const CsvRow& row, std::int64_t previous, std::int64_t t_ns, bool first) {
  if (!first && t_ns <= previous) row.Fail(0, "timestamps must be strictly increasing");
}

}  // namespace

std::string FormatTum(const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& p : trajectory) {
    const std::int64_t s = p.t_ns / kNsPerSecond, ns = p.t_ns % kNsPerSecond;
    char stamp[48];
    std::snprintf(stamp, sizeof stamp, "%lld.%09lld", static_cast<long long>(s),
                  static_cast<long long>(ns < 0 ? -ns : ns));
    out += stamp;
    const Eigen::Vector3d& t = p.world_from_body.translation;
    const Eigen::Quaterniond& q = p.world_from_body.rotation;
    for (double v : {t.x(), t.y(), t.z()}) Append(out, " %.9f", v);
    for (double v : {q.x(), q.y(), q.z(), q.w()}) Append(out, " %.12f", v);
    out += "\n";
  }
  return out;
}

Trajectory ParseTum(std::string_view text, std::string_view source) {
  Trajectory out;
  for (const CsvRow& row : ParseCsv(text, source, ' ')) {
    row.ExpectSize(8);
    const std::int64_t t_ns = row.SecondsAsNs(0);
    CheckIncreasing(row, out.empty() ? 0 : out.back().t_ns, t_ns, out.empty());
    StampedPose p;
    p.t_ns = t_ns;
    p.world_from_body.translation = {row.Double(1), row.Double(2), row.Double(3)};
    p.world_from_body.rotation =
        CheckedQuaternion(row, 4, row.Double(7), row.Double(4), row.Double(5), row.Double(6));
    out.push_back(p);
  }
  return out;
}

std::string FormatEurocStates(const std::vector<StampedState>& states) {
  std::string out =
      "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
      "q_RS_z [],v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],"
      "b_w_RS_S_y [rad s^-1],b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],"
      "b_a_RS_S_z [m s^-2]\n";
  for (const StampedState& s : states) {
    out += std::to_string(s.t_ns);
    const Eigen::Vector3d& t = s.world_from_body.translation;
    Eigen::Quaterniond q = s.world_from_body.rotation;
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of the two signs: w >= 0
    for (double v : {t.x(), t.y(), t.z()}) AppendExact(out, v);
    for (double v : {q.w(), q.x(), q.y(), q.z()}) AppendExact(out, v);
    for (const Eigen::Vector3d* vec : {&s.v_world_m_s, &s.gyro_bias_rad_s, &s.accel_bias_m_s2}) {
      for (int i = 0; i < 3; ++i) AppendExact(out, (*vec)(i));
    }
    out += "\n";
  }
  return out;
}

std::vector<StampedState> ParseEurocStates(std::string_view text, std::string_view source) {
  std::vector<StampedState> out;
  for (const CsvRow& row : ParseCsv(text, source, ',')) {
    row.ExpectSize(17);
    StampedState s;
    s.t_ns = row.Int(0);
    CheckIncreasing(row, out.empty() ? 0 : out.back().t_ns, s.t_ns, out.empty());
    s.world_from_body.translation = {row.Double(1), row.Double(2), row.Double(3)};
    s.world_from_body.rotation =
        CheckedQuaternion(row, 4, row.Double(4), row.Double(5), row.Double(6), row.Double(7));
    s.v_world_m_s = {row.Double(8), row.Double(9), row.Double(10)};
    s.gyro_bias_rad_s = {row.Double(11), row.Double(12), row.Double(13)};
    s.accel_bias_m_s2 = {row.Double(14), row.Double(15), row.Double(16)};
    out.push_back(s);
  }
  return out;
}

std::string FormatPoseCovariances(const std::vector<StampedPoseCovariance>& covariances) {
  std::string out = "#timestamp [ns],36 entries of the 6x6 row-major covariance of [dp (m), dtheta (rad)]\n";
  for (const StampedPoseCovariance& c : covariances) {
    out += std::to_string(c.t_ns);
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 6; ++k) AppendExact(out, c.covariance(r, k));
    }
    out += "\n";
  }
  return out;
}

std::vector<StampedPoseCovariance> ParsePoseCovariances(std::string_view text,
                                                        std::string_view source) {
  std::vector<StampedPoseCovariance> out;
  for (const CsvRow& row : ParseCsv(text, source, ',')) {
    row.ExpectSize(37);
    StampedPoseCovariance c;
    c.t_ns = row.Int(0);
    CheckIncreasing(row, out.empty() ? 0 : out.back().t_ns, c.t_ns, out.empty());
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 6; ++k) c.covariance(r, k) = row.Double(1 + 6 * r + k);
    }
    const double scale = c.covariance.cwiseAbs().maxCoeff();
    if (!((c.covariance - c.covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
      row.Fail("the covariance is not symmetric");
    }
    out.push_back(c);
  }
  return out;
}

std::string FormatKitti(const Trajectory& trajectory) {
  std::string out;
  if (trajectory.empty()) return out;
  const Rigid3d first_inverse = trajectory.front().world_from_body.Inverse();
  for (const StampedPose& p : trajectory) {
    const Eigen::Matrix<double, 3, 4> m = (first_inverse * p.world_from_body).ToMatrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) Append(out, (r == 0 && c == 0) ? "%.9e" : " %.9e", m(r, c));
    }
    out += "\n";
  }
  return out;
}

std::optional<Rigid3d> PoseAt(const Trajectory& trajectory, std::int64_t t_ns) {
  if (trajectory.empty() || t_ns < trajectory.front().t_ns || t_ns > trajectory.back().t_ns) {
    return std::nullopt;
  }
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_ns,
                                   [](const StampedPose& p, std::int64_t t) { return p.t_ns < t; });
  if (it->t_ns == t_ns) return it->world_from_body;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return Interpolate(a.world_from_body, b.world_from_body, s);
}

Trajectory PosesOf(const std::vector<StampedState>& states) {
  Trajectory out;
  out.reserve(states.size());
  for (const StampedState& s : states) out.push_back({s.t_ns, s.world_from_body});
  return out;
}

}  // namespace semnav
