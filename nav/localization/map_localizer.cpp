#include "nav/localization/map_localizer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "nav/core/csv.h"
#include "nav/core/errors.h"
#include "nav/core/time.h"
#include "nav/semantic/gate.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav {
namespace {

constexpr std::string_view kMapMatchLogHeader =
    "#t_ns,landmark_id,class,u_px,v_px,x_m,y_m,z_m,hamming,chi2,kept";

std::unique_ptr<MapSource> NotNull(std::unique_ptr<MapSource> map) {
  SEMNAV_CHECK(map != nullptr);
  return map;
}

}  // namespace

struct MapLocalizer::Impl {
  Impl(const LocalizationOptions& o, const CameraRig& r, const Eigen::Vector3d& g,
       const NavState& initial, std::unique_ptr<MapSource> m)
      : options((o.Validate(), o)),
        rig(r),
        map(NotNull(std::move(m))),
        gate(o.gate),
        orb(o.matching.orb),
        vio(o.odometry, r, g, initial),
        last_match_t_ns(initial.t_ns) {
    vio.SetKeyframeHook([this](const KeyframeContext& c, KeyframeInput& input) { OnKeyframe(c, input); });
  }

  void OnKeyframe(const KeyframeContext& context, KeyframeInput& input);
  std::vector<MatchFeature> Features(const KeyframeContext& context) const;

  LocalizationOptions options;
  CameraRig rig;
  std::unique_ptr<MapSource> map;
  SemanticGate gate;
  OrbExtractor orb;
  VisualInertialOdometry vio;
  std::int64_t last_match_t_ns;
  std::vector<KeyframeMatchRecord> records;
};

std::vector<MatchFeature> MapLocalizer::Impl::Features(const KeyframeContext& context) const {
  const OrbExtraction extraction = orb.Extract(context.frame.image);
  const std::optional<Image8>& labels = context.frame.labels;
  // Tracked observations bucketed by rounded pixel for the label-history association.
  const double r = options.matching.track_association_px;
  std::vector<MatchFeature> features;
  features.reserve(extraction.features.size());
  for (const OrbFeature& f : extraction.features) {
    MatchFeature m;
    m.pixel = f.pixel;
    m.level = f.level;
    m.descriptor = f.descriptor;
    const int x = static_cast<int>(std::lround(f.pixel.x()));
    const int y = static_cast<int>(std::lround(f.pixel.y()));
    if (labels && x >= 0 && y >= 0 && x < labels->width && y < labels->height) {
      m.label = SemanticClassFromIndex((*labels)(x, y)).value_or(SemanticClass::kVoid);
    }
    double best = r;
    for (const FeatureObservation& o : context.tracking.observations) {
      const double d = (o.pixel - f.pixel).norm();
      if (d <= best) {
        best = d;
        m.has_track = true;
        m.track_labels = o.label_counts;
      }
    }
    features.push_back(m);
  }
  return features;
}

void MapLocalizer::Impl::OnKeyframe(const KeyframeContext& context, KeyframeInput& input) {
  const auto start = std::chrono::steady_clock::now();
  const MapMatchingOptions& mo = options.matching;
  KeyframeMatchRecord record;
  record.t_ns = context.frame.t_ns;
  record.frame_index = context.tracking.frame_index;
  const double since_match_s = std::max(0.0, SecondsFromNs(context.frame.t_ns - last_match_t_ns));
  record.position_sigma_m = std::min(mo.max_position_sigma_m,
                                     mo.position_sigma_m + mo.position_sigma_growth_m_s * since_match_s);
  record.rotation_sigma_rad = std::min(
      mo.max_rotation_sigma_rad, mo.rotation_sigma_rad + mo.rotation_sigma_growth_rad_s * since_match_s);

  const Rigid3d world_from_cam = context.predicted.world_from_body * rig.body_from_cam;
  const std::vector<MapCandidate> candidates = map->InView(world_from_cam, rig.camera, mo.max_depth_m);
  MapMatchResult matched;
  if (!candidates.empty()) {
    const std::vector<MatchFeature> features = Features(context);
    record.num_features = static_cast<int>(features.size());
    matched = MatchMapLandmarks(candidates, features, context.predicted.world_from_body,
                                rig.body_from_cam, rig.camera, record.position_sigma_m,
                                record.rotation_sigma_rad, gate, mo);
  }
  record.stats = matched.stats;
  input.map_outlier_chi2 = mo.outlier_chi2;
  for (const MapMatch& m : matched.matches) {
    MapLandmarkObservation o;
    o.map_id = m.landmark_id;
    o.pixel = m.pixel;
    o.landmark_in_world_m = m.p_in_world;
    o.landmark_cov_m2 = m.cov_m2;
    input.map_observations.push_back(o);
  }
  if (!matched.matches.empty()) last_match_t_ns = context.frame.t_ns;
  record.matches = std::move(matched.matches);
  record.matching_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  records.push_back(record);
}

MapLocalizer::MapLocalizer(const LocalizationOptions& options, const CameraRig& rig,
                           const Eigen::Vector3d& gravity_in_world_m_s2, const NavState& initial,
                           std::unique_ptr<MapSource> map)
    : impl_(std::make_unique<Impl>(options, rig, gravity_in_world_m_s2, initial, std::move(map))) {}

MapLocalizer::~MapLocalizer() = default;

std::optional<OdometryFrame> MapLocalizer::AddEvent(const SensorEvent& event) {
  return impl_->vio.AddEvent(event);
}

const LocalizationOptions& MapLocalizer::options() const { return impl_->options; }
const MapSource& MapLocalizer::map() const { return *impl_->map; }

LocalizationResult MapLocalizer::Result() const {
  const Impl& m = *impl_;
  LocalizationResult r;
  r.odometry = m.vio.Result();
  r.keyframes = m.records;
  const std::set<MapObservationRef> rejected(r.odometry.rejected_map_observations.begin(),
                                             r.odometry.rejected_map_observations.end());
  for (KeyframeMatchRecord& k : r.keyframes) {
    for (MapMatch& match : k.matches) match.kept = !rejected.contains({k.t_ns, match.landmark_id});
  }
  // Stretches between keyframes with matches; the first keyframe (the initial state) counts
  // as matched, as the run starts from a known pose.
  std::int64_t anchor_t_ns = r.odometry.frames.empty() ? 0 : r.odometry.frames.front().state.t_ns;
  NoMatchStretch open;
  const auto close = [&](std::int64_t end_t_ns, bool until_end) {
    if (open.keyframes == 0) return;
    open.end_t_ns = end_t_ns;
    open.until_end = until_end;
    open.duration_s = SecondsFromNs(open.end_t_ns - open.start_t_ns);
    r.longest_no_match_s = std::max(r.longest_no_match_s, open.duration_s);
    if (open.duration_s >= m.options.matching.min_no_match_stretch_s) {
      r.no_match_stretches.push_back(open);
    }
    open = NoMatchStretch();
  };
  for (const KeyframeMatchRecord& k : r.keyframes) {
    r.total_matches += k.stats.matched;
    if (k.stats.matched > 0) {
      ++r.keyframes_with_matches;
      close(k.t_ns, false);
      anchor_t_ns = k.t_ns;
    } else {
      if (open.keyframes == 0) open.start_t_ns = anchor_t_ns;
      ++open.keyframes;
    }
  }
  if (!r.keyframes.empty()) close(r.keyframes.back().t_ns, true);
  return r;
}

LocalizationResult RunLocalization(const LocalizationOptions& options, const CameraRig& rig,
                                   const Eigen::Vector3d& gravity_in_world_m_s2,
                                   const NavState& initial, std::unique_ptr<MapSource> map,
                                   std::vector<SensorEvent> events) {
  SortEvents(events);
  MapLocalizer localizer(options, rig, gravity_in_world_m_s2, initial, std::move(map));
  for (const SensorEvent& e : events) localizer.AddEvent(e);
  return localizer.Result();
}

std::string FormatMapMatchLog(const std::vector<KeyframeMatchRecord>& keyframes) {
  std::string text = std::string(kMapMatchLogHeader) + "\n";
  char line[320];
  for (const KeyframeMatchRecord& k : keyframes) {
    for (const MapMatch& m : k.matches) {
      std::snprintf(line, sizeof line, "%lld,%lld,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%d\n",
                    static_cast<long long>(k.t_ns), static_cast<long long>(m.landmark_id),
                    std::string(Name(m.landmark_class)).c_str(), m.pixel.x(), m.pixel.y(),
                    m.p_in_world.x(), m.p_in_world.y(), m.p_in_world.z(), m.distance, m.chi2,
                    m.kept ? 1 : 0);
      text += line;
    }
  }
  return text;
}

std::vector<LoggedMapMatch> ParseMapMatchLog(std::string_view text, const std::string& source) {
  ExpectCsvHeader(text, kMapMatchLogHeader, source);
  std::vector<LoggedMapMatch> rows;
  for (const CsvRow& row : ParseCsv(text, source)) {
    row.ExpectSize(11);
    LoggedMapMatch logged;
    logged.t_ns = row.Int(0);
    MapMatch& m = logged.match;
    m.landmark_id = row.Int(1);
    const std::optional<SemanticClass> c = TryParseSemanticClass(row.Text(2));
    if (!c) row.Fail(2, "unknown semantic class");
    m.landmark_class = *c;
    m.pixel = Eigen::Vector2d(row.Double(3), row.Double(4));
    m.p_in_world = Eigen::Vector3d(row.Double(5), row.Double(6), row.Double(7));
    const std::int64_t distance = row.Int(8);
    if (distance < 0 || distance > 256) row.Fail(8, "Hamming distance outside [0, 256]");
    m.distance = static_cast<int>(distance);
    m.chi2 = row.Double(9);
    const std::int64_t kept = row.Int(10);
    if (kept != 0 && kept != 1) row.Fail(10, "kept must be 0 or 1");
    m.kept = kept == 1;
    rows.push_back(logged);
  }
  return rows;
}

}  // namespace semnav
