#include "nav/mapping/internal/map_assembly.h"

#include "nav/mapping/landmark_map.h"
#include "nav/mapping/map_writer.h"

namespace semnav::mapping_internal {

std::shared_ptr<const LandmarkMap> AssembleLandmarkMap(const MapDraft& draft) {
  auto map = std::make_shared<LandmarkMap>();
  map->geo_reference = {draft.lat_deg, draft.lon_deg, draft.h_m};
  map->provenance.source_drive = draft.source_drive;
  map->provenance.config_yaml = draft.config_yaml;
  map->provenance.semnav_version = draft.semnav_version;
  map->provenance.gate_policy = draft.gate_policy;
  map->provenance.created_by = draft.created_by;
  map->provenance.extra = draft.extra;
  map->landmarks.reserve(draft.landmarks.size());
  for (const DraftLandmark& d : draft.landmarks) {
    MapLandmark l;
    l.id = LandmarkId{d.id};
    l.position_in_world = d.position_in_world;
    l.covariance_m2 = d.covariance_m2;
    l.semantic_class = d.semantic_class;
    l.label_counts = d.label_counts;
    l.num_observations = d.num_observations;
    l.mean_reprojection_error_px = d.mean_reprojection_error_px;
    l.triangulation_angle_deg = d.triangulation_angle_deg;
    map->landmarks.push_back(l);
  }
  map->keyframes.reserve(draft.keyframes.size());
  for (const DraftKeyframe& d : draft.keyframes) {
    MapKeyframe k;
    k.id = KeyframeId{d.id};
    k.t_ns = d.t_ns;
    k.world_from_cam = d.world_from_cam;
    map->keyframes.push_back(k);
  }
  map->observations.reserve(draft.observations.size());
  for (const DraftObservation& d : draft.observations) {
    MapObservation o;
    o.landmark_id = LandmarkId{d.landmark_id};
    o.keyframe_id = KeyframeId{d.keyframe_id};
    o.pixel = d.pixel;
    o.octave = d.octave;
    o.size_px = d.size_px;
    o.angle_deg = d.angle_deg;
    o.label = d.label;
    o.descriptor = d.descriptor;
    map->observations.push_back(o);
  }
  return map;
}

void WriteAssembledMap(const std::filesystem::path& path, const LandmarkMap& map) {
  WriteLandmarkMap(path, map);
}

}  // namespace semnav::mapping_internal
