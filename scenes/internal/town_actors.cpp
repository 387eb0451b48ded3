// The town builder's parked and moving cars and pedestrians (town_builder_parts.h).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include "nav/core/errors.h"
#include "nav/core/random.h"
#include "town_builder_parts.h"

namespace semnav::scenes::internal::town {

void TownBuilder::AddCar(SceneObject& obj, RandomSequence& rng) {
  if (car_shapes_.empty()) {
    for (std::uint64_t i = 0; i < kCarShapes; ++i) {
      RandomSequence shape_rng = Rng("shape/car", i);
      car_shapes_.push_back(MakeCarShape(shape_rng));
    }
  }
  static constexpr std::array<std::array<float, 3>, 8> kPaint = {{{0.9f, 0.9f, 0.9f}, {0.05f, 0.05f, 0.06f},
      {0.55f, 0.56f, 0.58f}, {0.6f, 0.05f, 0.05f}, {0.08f, 0.15f, 0.45f}, {0.3f, 0.32f, 0.34f},
      {0.8f, 0.75f, 0.6f}, {0.1f, 0.3f, 0.15f}}};
  const CarShape& shape = car_shapes_[rng.UniformInt(kCarShapes)];
  const std::size_t paint = rng.UniformInt(kPaint.size());
  const auto key = std::make_pair(shape.texture, paint);
  auto it = car_materials_.find(key);
  if (it == car_materials_.end()) {
    const auto& c = kPaint[paint];
    it = car_materials_.emplace(key, AddMaterial("car_paint_" + std::to_string(car_materials_.size()),
                                                 shape.texture, {c[0], c[1], c[2], 1.0f})).first;
  }
  obj.parts.push_back({"body", shape.body, it->second, "", ""});
  obj.parts.push_back({"wheels", shape.wheels, tyre_, "", ""});
}

TownBuilder::CarShape TownBuilder::MakeCarShape(RandomSequence& rng) {
  const bool van = rng.Bernoulli(0.2);
  const double len = van ? rng.Uniform(4.8, 5.4) : rng.Uniform(3.9, 4.8);
  const double w = rng.Uniform(1.72, 1.92);
  const double h = van ? rng.Uniform(1.9, 2.2) : rng.Uniform(1.38, 1.6);
  const double belt = van ? 1.1 : 0.95;
  const int tex = car_tex_[rng.UniformInt(car_tex_.size())];
  TriMesh body, wheels;
  auto R = [](float u0, float v0, float u1, float v1) { return UvRect{{u0, v0}, {u1 - u0, 0}, {0, v1 - v0}}; };
  BoxUv lower;
  lower.faces[0] = R(1, 0, 0, 0.25f);      // right side (-y), mirrored so the front is at +x
  lower.faces[1] = R(0, 0.5f, 0.5f, 0.75f);  // front (+x)
  lower.faces[2] = R(0, 0, 1, 0.25f);      // left side (+y)
  lower.faces[3] = R(0.5f, 0.5f, 1, 0.75f);  // back (-x)
  lower.faces[4] = R(0.5f, 0.75f, 1, 1);     // bonnet/boot
  AddBox(body, {-len / 2, -w / 2, 0.3}, {len / 2, w / 2, belt}, lower);
  BoxUv cabin;
  cabin.faces[0] = R(1, 0.25f, 0, 0.5f);
  cabin.faces[1] = R(0, 0.75f, 0.5f, 1);
  cabin.faces[2] = R(0, 0.25f, 1, 0.5f);
  cabin.faces[3] = R(0, 0.75f, 0.5f, 1);
  cabin.faces[4] = R(0.5f, 0.75f, 1, 1);
  const double cx0 = van ? -len / 2 + 0.05 : -len * 0.32, cx1 = van ? len * 0.3 : len * 0.18;
  AddBox(body, {cx0, -w / 2 + 0.08, belt}, {cx1, w / 2 - 0.08, h}, cabin);
  const double r = 0.32;
  for (double x : {-len * 0.33, len * 0.32}) {
    AddCylinder(wheels, {x, w / 2 - 0.22, r}, {x, w / 2 + 0.01, r}, r, r, 10, true);
    AddCylinder(wheels, {x, -w / 2 + 0.22, r}, {x, -w / 2 - 0.01, r}, r, r, 10, true);
  }
  return CarShape{std::make_shared<const TriMesh>(std::move(body)),
                  std::make_shared<const TriMesh>(std::move(wheels)), tex};
}

void TownBuilder::BuildParkedCars() {
  const std::array<const char*, 3> variants = {"parked_A", "parked_B", "parked_C"};
  for (std::size_t si = 0; si < segments_.size(); ++si) {
    const Segment& s = segments_[si];
    if (s.junction) continue;
    const Vector2d d = (s.b - s.a).normalized();
    const double len = (s.b - s.a).norm();
    for (int side = 0; side < 2; ++side) {
      // Right-hand traffic: on the right of d cars face d, on the left they face -d.
      const Vector2d heading = side == 0 ? d : Vector2d(-d);
      const Vector2d lateral = -Left(heading) * (hw_ - 1.15);
      int slot = 0;
      for (double x = kJunctionZone + 7.0; x + 3.5 < len - kJunctionZone - 5.0; x += 6.5, ++slot) {
        for (int v = 0; v < 3; ++v) {
          RandomSequence rng = Rng("parked", si * 2 + static_cast<std::uint64_t>(side),
                                   static_cast<std::uint64_t>(slot * 3 + v));
          if (!rng.Bernoulli(D_.parked_occupancy)) continue;
          SceneObject& obj = NewObject("car_" + std::to_string(si) + "_" + std::to_string(side) + "_" +
                                           std::to_string(slot) + variants[v], SemanticClass::kVehicle);
          obj.variant = variants[v];
          obj.variant_group = "parked";
          obj.position = V3(s.a + d * (x + 3.25) + lateral + Left(heading) * rng.Uniform(-0.1, 0.15), 0.0);
          obj.yaw_rad = Yaw(heading) + rng.Uniform(-0.03, 0.03);
          AddCar(obj, rng);
        }
      }
    }
  }
}

// A closed path with arcs, as dense points; keyframes are taken at its vertices.
std::vector<Vector2d> TownBuilder::RoundedLoop(const std::vector<Vector2d>& corners, double radius) {
  std::vector<Vector2d> out;
  const std::size_t n = corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d& p = corners[i];
    const Vector2d a = (p - corners[(i + n - 1) % n]).normalized();
    const Vector2d b = (corners[(i + 1) % n] - p).normalized();
    const double turn = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    if (radius <= 0.0 || std::abs(turn) < 1e-6) {
      out.push_back(p);
      continue;
    }
    const double cut = radius * std::tan(std::abs(turn) / 2);
    const Vector2d start = p - a * cut;
    const Vector2d centre = start + (turn > 0 ? Left(a) : Vector2d(-Left(a))) * radius;
    const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(turn) / (M_PI / 16))));
    const double a0 = std::atan2(start.y() - centre.y(), start.x() - centre.x());
    for (int k = 0; k <= steps; ++k) {
      const double ang = a0 + turn * k / steps;
      out.push_back(centre + radius * Vector2d(std::cos(ang), std::sin(ang)));
    }
  }
  return out;
}

std::vector<Vector2d> TownBuilder::Offset(const std::vector<Vector2d>& loop, double right) {
  std::vector<Vector2d> out;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d a = (loop[i] - loop[(i + n - 1) % n]).normalized();
    const Vector2d b = (loop[(i + 1) % n] - loop[i]).normalized();
    Vector2d t = a + b;
    t = t.norm() > 1e-9 ? t.normalized() : b;
    const double cos_half = std::max(0.3, t.dot(b));
    out.push_back(loop[i] - Left(t) * (right / cos_half));
  }
  return out;
}

// Keyframes of an actor moving at `speed` around a closed loop, starting at arc length
// `phase` along it.
ActorTrack TownBuilder::LoopTrack(const std::vector<Vector2d>& loop, double z, double speed, double phase) {
  const std::size_t n = loop.size();
  std::vector<double> cum(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) cum[i + 1] = cum[i] + (loop[(i + 1) % n] - loop[i]).norm();
  const double total = cum[n];
  phase = std::fmod(std::fmod(phase, total) + total, total);
  std::size_t k = 0;
  while (k + 1 < n && cum[k + 1] <= phase) ++k;
  auto tangent = [&](std::size_t i) {
    const Vector2d a = (loop[i % n] - loop[(i + n - 1) % n]).normalized();
    const Vector2d b = (loop[(i + 1) % n] - loop[i % n]).normalized();
    return Yaw(a + b);
  };
  const Vector2d seg = loop[(k + 1) % n] - loop[k];
  const Vector2d start = loop[k] + seg * ((phase - cum[k]) / std::max(1e-9, cum[k + 1] - cum[k]));
  ActorTrack t;
  t.times_s.push_back(0.0);
  t.positions.push_back(V3(start, z));
  t.yaws_rad.push_back(Yaw(seg));
  double s = 0.0;
  Vector2d prev = start;
  // Every vertex once, from the one after the start round to the start's own segment.
  for (std::size_t j = 1; j <= n; ++j) {
    const Vector2d& p = loop[(k + j) % n];
    const double step = (p - prev).norm();
    if (step < 1e-6) continue;
    s += step;
    prev = p;
    t.times_s.push_back(s / speed);
    t.positions.push_back(V3(p, z));
    t.yaws_rad.push_back(tangent(k + j));
  }
  s += (start - prev).norm();
  if (s / speed <= t.times_s.back() + 1e-6) {  // the start coincides with the last vertex
    t.times_s.pop_back();
    t.positions.pop_back();
    t.yaws_rad.pop_back();
  }
  t.times_s.push_back(s / speed);
  t.positions.push_back(t.positions.front());
  t.yaws_rad.push_back(t.yaws_rad.front());
  return t;
}

// A there-and-back path along a straight piece, turning on a semicircle at each end.
std::vector<Vector2d> TownBuilder::Shuttle(const Vector2d& a, const Vector2d& b, double offset) {
  const Vector2d d = (b - a).normalized();
  const Vector2d right = -Left(d);
  std::vector<Vector2d> out;
  const int steps = 8;
  // Forward on the right, U-turn around b, back on the other side, U-turn around a.
  out.push_back(a + right * offset);
  for (int k = 0; k <= steps; ++k) {
    const double ang = -M_PI / 2 + M_PI * k / steps;  // from right (-90 deg) to left
    out.push_back(b + offset * (d * std::cos(ang) + Left(d) * std::sin(ang)));
  }
  for (int k = 0; k <= steps; ++k) {
    const double ang = M_PI / 2 + M_PI * k / steps;
    out.push_back(a + offset * (d * std::cos(ang) + Left(d) * std::sin(ang)));
  }
  out.pop_back();  // equals the first point
  return out;
}

void TownBuilder::BuildTraffic() {
  const double lane = L_.lane_width_m / 2;
  std::vector<Vector2d> ring = RingCentre();
  std::reverse(ring.begin(), ring.end());  // oncoming: clockwise
  const std::vector<Vector2d> oncoming = Offset(ring, lane);
  double ring_len = 0.0;
  for (std::size_t i = 0; i < oncoming.size(); ++i) ring_len += (oncoming[(i + 1) % oncoming.size()] - oncoming[i]).norm();
  for (int v = 1; v <= D_.traffic_variants; ++v) {
    const std::string variant = "traffic_" + std::to_string(v);
    const double speed = Rng("traffic/ring_speed", static_cast<std::uint64_t>(v)).Uniform(7.0, 11.0);
    for (int c = 0; c < D_.traffic_cars_ring; ++c) {
      RandomSequence rng = Rng("traffic/ring", static_cast<std::uint64_t>(v), static_cast<std::uint64_t>(c));
      SceneObject& obj = NewObject("traffic_" + std::to_string(v) + "_ring_" + std::to_string(c), SemanticClass::kVehicle);
      obj.variant = variant;
      obj.variant_group = "traffic";
      AddCar(obj, rng);
      const double phase = (c + rng.Uniform(0.0, 0.5)) * ring_len / std::max(1, D_.traffic_cars_ring);
      obj.track = LoopTrack(oncoming, 0.0, speed, phase);
    }
    std::uint64_t street = 0;
    for (const Segment& s : segments_) {
      if (s.junction || s.ring) continue;
      const Vector2d d = (s.b - s.a).normalized();
      const Vector2d a = s.a + d * (kJunctionZone + 3.0), b = s.b - d * (kJunctionZone + 3.0);
      if ((b - a).dot(d) < 10.0) continue;
      const std::vector<Vector2d> path = Shuttle(a, b, lane);
      const double len = 2 * (b - a).norm() + 2 * M_PI * lane;
      const double sp = Rng("traffic/street_speed", static_cast<std::uint64_t>(v), street).Uniform(5.0, 9.0);
      for (int c = 0; c < D_.traffic_cars_per_street; ++c) {
        RandomSequence rng = Rng("traffic/street", static_cast<std::uint64_t>(v), street * 64 + static_cast<std::uint64_t>(c));
        SceneObject& obj = NewObject("traffic_" + std::to_string(v) + "_street_" + std::to_string(street) + "_" +
                                         std::to_string(c), SemanticClass::kVehicle);
        obj.variant = variant;
        obj.variant_group = "traffic";
        AddCar(obj, rng);
        obj.track = LoopTrack(path, 0.0, sp, (c + rng.Uniform(0.0, 0.3)) * len / D_.traffic_cars_per_street);
      }
      ++street;
    }
  }
}

TriMesh TownBuilder::PedestrianMesh(RandomSequence& rng, double& height) {
  height = rng.Uniform(1.55, 1.9);
  const double k = height / 1.75;
  TriMesh m;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const double stride = rng.Uniform(-0.12, 0.12);
  AddOrientedBox(m, {stride, 0.1 * k, 0.43 * k}, X, Y, Z, {0.07 * k, 0.07 * k, 0.43 * k});
  AddOrientedBox(m, {-stride, -0.1 * k, 0.43 * k}, X, Y, Z, {0.07 * k, 0.07 * k, 0.43 * k});
  AddOrientedBox(m, {0, 0, 1.15 * k}, X, Y, Z, {0.12 * k, 0.22 * k, 0.3 * k});
  AddOrientedBox(m, {-stride, 0.29 * k, 1.12 * k}, X, Y, Z, {0.05 * k, 0.05 * k, 0.3 * k});
  AddOrientedBox(m, {stride, -0.29 * k, 1.12 * k}, X, Y, Z, {0.05 * k, 0.05 * k, 0.3 * k});
  return m;
}

void TownBuilder::AddPedestrian(SceneObject& obj, RandomSequence& rng) {
  double height = 1.75;
  TriMesh body = PedestrianMesh(rng, height);
  TriMesh head;
  AddLumpyEllipsoid(head, {0, 0, height - 0.12}, {0.1, 0.09, 0.12}, 1, 0.05, rng.Bits());
  const Vector4f cloth(static_cast<float>(rng.Uniform(0.05, 0.8)), static_cast<float>(rng.Uniform(0.05, 0.8)),
                       static_cast<float>(rng.Uniform(0.05, 0.8)), 1.0f);
  AddPart(obj, "body", std::move(body), AddMaterial(obj.name, fabric_tex_, cloth));
  AddPart(obj, "head", std::move(head), skin_);
}

void TownBuilder::BuildWalkersAroundBlock(const Block& b, std::size_t index) {
  const double inset = 0.5 * pw_;
  const Rect& r = b.rect;
  const std::vector<Vector2d> loop = RoundedLoop(
      {{r.x0 + inset, r.y0 + inset}, {r.x1 - inset, r.y0 + inset}, {r.x1 - inset, r.y1 - inset},
       {r.x0 + inset, r.y1 - inset}}, 1.0);
  const double perimeter = 2 * ((r.x1 - r.x0) + (r.y1 - r.y0));
  for (int v = 1; v <= D_.traffic_variants; ++v) {
    RandomSequence count_rng = Rng("walkers/count", index, static_cast<std::uint64_t>(v));
    const int n = static_cast<int>(std::floor(D_.pedestrians_per_block + count_rng.Uniform()));
    for (int i = 0; i < n; ++i) {
      RandomSequence rng = Rng("walkers", index, static_cast<std::uint64_t>(v * 1000 + i));
      SceneObject& obj = NewObject("pedestrian_" + std::to_string(index) + "_" + std::to_string(v) + "_" +
                                       std::to_string(i), SemanticClass::kPedestrian);
      obj.variant = "traffic_" + std::to_string(v);
      obj.variant_group = "traffic";
      AddPedestrian(obj, rng);
      std::vector<Vector2d> path = Offset(loop, rng.Uniform(-0.35, 0.35));
      if (rng.Bernoulli(0.5)) std::reverse(path.begin(), path.end());
      obj.track = LoopTrack(path, kh_, rng.Uniform(1.0, 1.6), rng.Uniform(0.0, perimeter));
    }
  }
}

}  // namespace semnav::scenes::internal::town
