#pragma once
// The bridge between the map builder and the map store. The estimator's headers
// (nav/estimation/nav_state.h) and the map store's (nav/mapping/landmark_map.h) both declare a
// `semnav::LandmarkId`, so no translation unit may include both: the builder fills this plain
// MapDraft (no id types of either side) and map_assembly.cpp, which sees only the store's
// headers, turns it into a LandmarkMap and writes it. LandmarkMap is only forward-declared
// here.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nav/core/geometry.h"
#include "nav/core/semantic_class.h"
#include "nav/semantic/label_histogram.h"

namespace semnav {

struct LandmarkMap;

namespace mapping_internal {

/// One selected landmark (fields as MapLandmark, ids as plain integers).
struct DraftLandmark {
  std::int64_t id = 0;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();  // ENU [m]
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();       // ENU [m^2]
  SemanticClass semantic_class = SemanticClass::kVoid;
  LabelHistogram label_counts;
  int num_observations = 0;
  double mean_reprojection_error_px = 0.0;
  double triangulation_angle_deg = 0.0;
};

/// One keyframe (fields as MapKeyframe).
struct DraftKeyframe {
  std::int64_t id = 0;
  std::int64_t t_ns = 0;
  Rigid3d world_from_cam;
};

/// One stored observation (fields as MapObservation).
struct DraftObservation {
  std::int64_t landmark_id = 0;
  std::int64_t keyframe_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  int octave = 0;
  double size_px = 31.0;
  double angle_deg = 0.0;
  SemanticClass label = SemanticClass::kVoid;
  std::array<std::uint8_t, 32> descriptor{};
};

/// Everything a LandmarkMap holds.
struct MapDraft {
  double lat_deg = 0.0, lon_deg = 0.0, h_m = 0.0;  // geo-reference (WGS84)
  std::string source_drive, config_yaml, semnav_version, gate_policy, created_by;
  std::map<std::string, std::string> extra;
  std::vector<DraftLandmark> landmarks;
  std::vector<DraftKeyframe> keyframes;
  std::vector<DraftObservation> observations;
};

/// The LandmarkMap of a draft (a copy of every field).
std::shared_ptr<const LandmarkMap> AssembleLandmarkMap(const MapDraft& draft);

/// WriteLandmarkMap(path, map) (nav/mapping/map_writer.h): atomic, one transaction; throws
/// InputError as that function does.
void WriteAssembledMap(const std::filesystem::path& path, const LandmarkMap& map);

}  // namespace mapping_internal
}  // namespace semnav
