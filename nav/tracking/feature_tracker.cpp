#include "nav/tracking/feature_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "cv_image.h"
#include "epipolar.h"
#include "nav/core/errors.h"
#include "nav/core/random.h"

namespace semnav {

std::string_view Name(TrackEndReason r) {
  switch (r) {
    case TrackEndReason::kOutOfView: return "out_of_view";
    case TrackEndReason::kFlowFailed: return "flow_failed";
    case TrackEndReason::kRejected: return "rejected";
    case TrackEndReason::kMaxLength: return "max_length";
  }
  return "out_of_view";
}

std::string_view Name(TrackingStatus s) {
  switch (s) {
    case TrackingStatus::kOk: return "ok";
    case TrackingStatus::kTooFewFeatures: return "too_few_features";
    case TrackingStatus::kTrackLost: return "track_lost";
  }
  return "ok";
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Process CPU time (all threads: OpenCV's flow runs in parallel) [ms].
double CpuMs() { return 1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Track {
  TrackId id;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();
  LabelHistogram counts;
  int length = 0;
  OrbDescriptor descriptor{};
  bool in_keyframe = false;
  Eigen::Vector2d keyframe_pixel = Eigen::Vector2d::Zero();
};

// Spatial hash of live track positions for the min-distance rule.
class OccupancyGrid {
 public:
  OccupancyGrid(int width, int height, double min_distance)
      : cell_(std::max(1.0, min_distance)),
        cols_(static_cast<int>(std::ceil(width / cell_)) + 1),
        rows_(static_cast<int>(std::ceil(height / cell_)) + 1),
        min_distance2_(min_distance * min_distance),
        cells_(static_cast<std::size_t>(cols_) * rows_) {}

  bool Free(const Eigen::Vector2d& p) const {
    const int cx = Cx(p.x()), cy = Cy(p.y());
    for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(cols_ - 1, cx + 1); ++x) {
        for (const Eigen::Vector2d& q : cells_[static_cast<std::size_t>(y) * cols_ + x]) {
          if ((q - p).squaredNorm() < min_distance2_) return false;
        }
      }
    }
    return true;
  }
  void Add(const Eigen::Vector2d& p) {
    cells_[static_cast<std::size_t>(Cy(p.y())) * cols_ + Cx(p.x())].push_back(p);
  }

 private:
  int Cx(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, cols_ - 1); }
  int Cy(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_)), 0, rows_ - 1); }

  double cell_;
  int cols_, rows_;
  double min_distance2_;
  std::vector<std::vector<Eigen::Vector2d>> cells_;
};

SemanticClass LabelAt(const std::optional<Image8>& labels, const Eigen::Vector2d& pixel) {
  if (!labels) return SemanticClass::kVoid;
  const int x = std::clamp(static_cast<int>(std::lround(pixel.x())), 0, labels->width - 1);
  const int y = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, labels->height - 1);
  return SemanticClassFromIndex((*labels)(x, y)).value_or(SemanticClass::kVoid);
}

}  // namespace

struct FeatureTracker::Impl {
  Impl(const PinholeRadtan& camera, const TrackerOptions& options)
      : camera(camera), options(options), extractor(options.orb) {}

  bool InBorder(const Eigen::Vector2d& p) const {
    const double b = options.border_px;
    return p.x() >= b && p.y() >= b && p.x() <= camera.width - 1 - b &&
           p.y() <= camera.height - 1 - b;
  }

  PinholeRadtan camera;
  TrackerOptions options;
  OrbExtractor extractor;
  std::vector<Track> tracks;
  std::vector<cv::Mat> prev_pyramid;
  cv::Mat prev_image;  // owns the pixels prev_pyramid[0] may point into
  std::int64_t next_id = 0;
  std::int64_t frame_index = 0;
  std::optional<std::int64_t> last_t_ns;
  std::int64_t last_keyframe_t_ns = 0;
  int keyframe_num_tracks = 0;
};

FeatureTracker::FeatureTracker(const PinholeRadtan& camera, const TrackerOptions& options) {
  options.Validate();
  impl_ = std::make_unique<Impl>(camera, options);
}

FeatureTracker::~FeatureTracker() = default;
FeatureTracker::FeatureTracker(FeatureTracker&&) noexcept = default;
FeatureTracker& FeatureTracker::operator=(FeatureTracker&&) noexcept = default;

const TrackerOptions& FeatureTracker::options() const { return impl_->options; }

int FeatureTracker::num_active_tracks() const { return static_cast<int>(impl_->tracks.size()); }

void FeatureTracker::Reset() {
  impl_->tracks.clear();
  impl_->prev_pyramid.clear();
  impl_->prev_image.release();
}

TrackingResult FeatureTracker::Process(const CameraFrame& frame,
                                       const std::optional<Eigen::Quaterniond>& cur_cam_from_prev_cam) {
  Impl& m = *impl_;
  const TrackerOptions& o = m.options;
  const std::string where = "camera frame t_ns=" + std::to_string(frame.t_ns);
  if (frame.image.empty() || frame.image.width != m.camera.width ||
      frame.image.height != m.camera.height ||
      frame.image.data.size() != static_cast<std::size_t>(frame.image.width) * frame.image.height) {
    throw InputError(where + ": image is " + std::to_string(frame.image.width) + "x" +
                     std::to_string(frame.image.height) + ", the camera is " +
                     std::to_string(m.camera.width) + "x" + std::to_string(m.camera.height));
  }
  if (frame.labels && (frame.labels->width != frame.image.width ||
                       frame.labels->height != frame.image.height ||
                       frame.labels->data.size() != frame.image.data.size())) {
    throw InputError(where + ": label image is " + std::to_string(frame.labels->width) + "x" +
                     std::to_string(frame.labels->height) + ", the image is " +
                     std::to_string(frame.image.width) + "x" + std::to_string(frame.image.height));
  }
  if (m.last_t_ns && frame.t_ns <= *m.last_t_ns) {
    throw InputError(where + ": timestamps must increase (previous frame t_ns=" +
                     std::to_string(*m.last_t_ns) + ")");
  }

  const Clock::time_point start = Clock::now();
  const double cpu_start = CpuMs();
  TrackingResult result;
  result.t_ns = frame.t_ns;
  result.frame_index = m.frame_index;
  const bool first_frame = !m.last_t_ns.has_value() || m.prev_pyramid.empty();

  // ---- 1. max length ------------------------------------------------------------------
  std::vector<Track> live;
  live.reserve(m.tracks.size());
  for (Track& t : m.tracks) {
    if (t.length >= o.max_track_length) {
      result.ended.push_back({t.id, TrackEndReason::kMaxLength, t.length, t.counts});
    } else {
      live.push_back(std::move(t));
    }
  }
  const int num_previous = static_cast<int>(live.size());

  // ---- 2. optical flow ----------------------------------------------------------------
  Clock::time_point stage = Clock::now();
  double cpu_stage = CpuMs();
  cv::Mat image = tracking_internal::CvView(frame.image).clone();
  std::vector<cv::Mat> pyramid;
  const cv::Size window(o.klt.window_px, o.klt.window_px);
  cv::buildOpticalFlowPyramid(image, pyramid, window, o.klt.pyramid_levels, true);
  std::vector<Track> continued;
  std::vector<Eigen::Vector2d> prev_normalized;
  if (!live.empty() && !m.prev_pyramid.empty()) {
    std::vector<cv::Point2f> prev_pts(live.size()), cur_pts(live.size()), back_pts(live.size());
    int flags = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
      prev_pts[i] = cv::Point2f(static_cast<float>(live[i].pixel.x()),
                                static_cast<float>(live[i].pixel.y()));
      cur_pts[i] = prev_pts[i];
      if (cur_cam_from_prev_cam) {
        const Eigen::Vector3d ray = *cur_cam_from_prev_cam *
                                    Eigen::Vector3d(live[i].normalized.x(), live[i].normalized.y(), 1.0);
        const std::optional<Eigen::Vector2d> predicted = m.camera.ProjectUnbounded(ray);
        if (predicted) {
          cur_pts[i] = cv::Point2f(static_cast<float>(predicted->x()),
                                   static_cast<float>(predicted->y()));
        }
      }
    }
    if (cur_cam_from_prev_cam) flags = cv::OPTFLOW_USE_INITIAL_FLOW;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    o.klt.max_iterations, o.klt.epsilon_px);
    std::vector<std::uint8_t> status, back_status;
    std::vector<float> error, back_error;
    cv::calcOpticalFlowPyrLK(m.prev_pyramid, pyramid, prev_pts, cur_pts, status, error, window,
                             o.klt.pyramid_levels, criteria, flags);
    back_pts = prev_pts;
    cv::calcOpticalFlowPyrLK(pyramid, m.prev_pyramid, cur_pts, back_pts, back_status, back_error,
                             window, o.klt.pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
    const double max_fb2 = o.klt.max_forward_backward_px * o.klt.max_forward_backward_px;
    for (std::size_t i = 0; i < live.size(); ++i) {
      Track& t = live[i];
      const Eigen::Vector2d p(cur_pts[i].x, cur_pts[i].y);
      const double dx = back_pts[i].x - prev_pts[i].x, dy = back_pts[i].y - prev_pts[i].y;
      if (!status[i] || !back_status[i] || !std::isfinite(p.x()) || !std::isfinite(p.y()) ||
          dx * dx + dy * dy > max_fb2) {
        result.ended.push_back({t.id, TrackEndReason::kFlowFailed, t.length, t.counts});
        ++result.num_flow_failed;
        continue;
      }
      if (!m.InBorder(p)) {
        result.ended.push_back({t.id, TrackEndReason::kOutOfView, t.length, t.counts});
        continue;
      }
      prev_normalized.push_back(t.normalized);
      t.pixel = p;
      continued.push_back(std::move(t));
    }
  }
  result.timings.track_ms = MsSince(stage);
  result.timings.track_cpu_ms = CpuMs() - cpu_stage;

  // ---- 3. undistortion and epipolar rejection ----------------------------------------
  stage = Clock::now();
  cpu_stage = CpuMs();
  {
    std::vector<Track> undistorted;
    std::vector<Eigen::Vector2d> prev_kept;
    for (std::size_t i = 0; i < continued.size(); ++i) {
      Track& t = continued[i];
      const std::optional<Eigen::Vector3d> ray = m.camera.Unproject(t.pixel);
      if (!ray) {
        result.ended.push_back({t.id, TrackEndReason::kOutOfView, t.length, t.counts});
        continue;
      }
      t.normalized = Eigen::Vector2d(ray->x() / ray->z(), ray->y() / ray->z());
      prev_kept.push_back(prev_normalized[i]);
      undistorted.push_back(std::move(t));
    }
    continued = std::move(undistorted);
    prev_normalized = std::move(prev_kept);
  }
  std::string rejection_note;
  if (o.rejection.enabled && static_cast<int>(continued.size()) >= o.rejection.min_points) {
    std::vector<Eigen::Vector2d> cur_normalized(continued.size());
    for (std::size_t i = 0; i < continued.size(); ++i) cur_normalized[i] = continued[i].normalized;
    const double threshold = o.rejection.threshold_px / (0.5 * (m.camera.fx + m.camera.fy));
    tracking_internal::EpipolarCheck check;
    if (cur_cam_from_prev_cam) {
      RandomSequence random = RandomStream(o.rejection.seed, "nav/tracking/rotation_prior_ransac")
                                  .At(static_cast<std::uint64_t>(m.frame_index));
      check = tracking_internal::RotationPriorRansac(
          prev_normalized, cur_normalized, cur_cam_from_prev_cam->normalized().toRotationMatrix(),
          threshold, std::min(o.rejection.max_iterations, 500), random);
    } else {
      check = tracking_internal::EssentialRansac(prev_normalized, cur_normalized, threshold,
                                                 o.rejection.confidence,
                                                 o.rejection.max_iterations,
                                                 o.rejection.seed + static_cast<std::uint64_t>(m.frame_index));
    }
    if (!check.estimated) rejection_note = "; epipolar check skipped: " + check.method;
    std::vector<Track> kept;
    kept.reserve(continued.size());
    for (std::size_t i = 0; i < continued.size(); ++i) {
      if (check.inlier[i]) {
        kept.push_back(std::move(continued[i]));
      } else {
        const Track& t = continued[i];
        result.ended.push_back({t.id, TrackEndReason::kRejected, t.length, t.counts});
        ++result.num_rejected;
      }
    }
    continued = std::move(kept);
  }
  result.timings.reject_ms = MsSince(stage);
  result.timings.reject_cpu_ms = CpuMs() - cpu_stage;
  result.num_tracked = static_cast<int>(continued.size());

  // ---- 4. keyframe (before detection: born tracks never count) ------------------------
  const bool track_lost =
      !first_frame && num_previous > 0 && result.num_tracked < o.min_tracked_features;
  std::vector<double> parallax;
  for (const Track& t : continued) {
    if (t.in_keyframe) parallax.push_back((t.pixel - t.keyframe_pixel).norm());
  }
  if (!parallax.empty()) {
    const auto mid = parallax.begin() + parallax.size() / 2;
    std::nth_element(parallax.begin(), mid, parallax.end());
    result.median_parallax_px = *mid;
  }
  result.tracked_fraction =
      m.keyframe_num_tracks > 0 ? static_cast<double>(parallax.size()) / m.keyframe_num_tracks : 1.0;
  const double since_keyframe_s = (frame.t_ns - m.last_keyframe_t_ns) * 1e-9;
  result.is_keyframe = first_frame || track_lost ||
                       result.median_parallax_px >= o.keyframe.min_parallax_px ||
                       result.tracked_fraction < o.keyframe.min_tracked_fraction ||
                       since_keyframe_s >= o.keyframe.max_interval_s;

  // ---- 5. new tracks ------------------------------------------------------------------
  stage = Clock::now();
  cpu_stage = CpuMs();
  std::vector<Track> born;
  const int num_continued = static_cast<int>(continued.size());
  result.detection_ran =
      num_continued < o.max_tracks &&
      (first_frame || (o.detection.at_keyframes && result.is_keyframe) ||
       num_continued < o.detection.min_live_fraction * o.max_tracks);
  if (result.detection_ran) {
    // Candidates strongest FAST response first; only the chosen ones are described.
    std::vector<Eigen::Vector2d> chosen_normalized;
    const OrbExtraction extraction =
        m.extractor.Extract(frame.image, [&](const std::vector<OrbFeature>& detected) {
          result.num_detected = static_cast<int>(detected.size());
          std::vector<int> order(detected.size());
          std::iota(order.begin(), order.end(), 0);
          std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
            return detected[a].response > detected[b].response;
          });
          OccupancyGrid grid(m.camera.width, m.camera.height, o.min_distance_px);
          for (const Track& t : continued) grid.Add(t.pixel);
          std::vector<int> chosen;
          int count = num_continued;
          for (int idx : order) {
            if (count >= o.max_tracks) break;
            const Eigen::Vector2d& pixel = detected[idx].pixel;
            if (!m.InBorder(pixel) || !grid.Free(pixel)) continue;
            const std::optional<Eigen::Vector3d> ray = m.camera.Unproject(pixel);
            if (!ray) continue;
            grid.Add(pixel);
            chosen.push_back(idx);
            chosen_normalized.emplace_back(ray->x() / ray->z(), ray->y() / ray->z());
            ++count;
          }
          return chosen;
        });
    for (std::size_t i = 0; i < extraction.features.size(); ++i) {
      const OrbFeature& f = extraction.features[i];
      Track t;
      t.id = TrackId{m.next_id++};
      t.pixel = f.pixel;
      t.normalized = chosen_normalized[i];
      t.descriptor = f.descriptor;
      born.push_back(std::move(t));
    }
  }
  result.num_new = static_cast<int>(born.size());
  result.timings.detect_ms = MsSince(stage);
  result.timings.detect_cpu_ms = CpuMs() - cpu_stage;

  // ---- 6. labels and observations -----------------------------------------------------
  m.tracks.clear();
  m.tracks.reserve(continued.size() + born.size());
  for (Track& t : continued) m.tracks.push_back(std::move(t));
  for (Track& t : born) m.tracks.push_back(std::move(t));
  result.observations.reserve(m.tracks.size());
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    Track& t = m.tracks[i];
    FeatureObservation obs;
    obs.track_id = t.id;
    obs.pixel = t.pixel;
    obs.normalized = t.normalized;
    obs.label = LabelAt(frame.labels, t.pixel);
    t.counts.Add(obs.label);
    ++t.length;
    obs.label_counts = t.counts;
    obs.track_length = t.length;
    obs.is_new = i >= continued.size();
    obs.descriptor = t.descriptor;
    result.observations.push_back(std::move(obs));
  }
  result.num_lost = static_cast<int>(result.ended.size());

  // ---- status and keyframe bookkeeping ------------------------------------------------
  const int num_observed = static_cast<int>(result.observations.size());
  if (track_lost) {
    result.status = TrackingStatus::kTrackLost;
  } else if (num_observed < o.min_features) {
    result.status = TrackingStatus::kTooFewFeatures;
  }
  if (result.is_keyframe) {
    for (Track& t : m.tracks) {
      t.in_keyframe = true;
      t.keyframe_pixel = t.pixel;
    }
    m.keyframe_num_tracks = static_cast<int>(m.tracks.size());
    m.last_keyframe_t_ns = frame.t_ns;
  }

  m.prev_image = image;
  m.prev_pyramid = std::move(pyramid);
  m.last_t_ns = frame.t_ns;
  ++m.frame_index;

  std::ostringstream msg;
  msg << Name(result.status) << ": " << num_observed << " features (" << result.num_tracked
      << " tracked, " << result.num_new << " new), " << result.num_lost << " lost ("
      << result.num_flow_failed << " flow, " << result.num_rejected << " rejected)"
      << (result.is_keyframe ? ", keyframe" : "") << rejection_note;
  result.message = msg.str();
  result.timings.total_ms = MsSince(start);
  result.timings.total_cpu_ms = CpuMs() - cpu_start;
  return result;
}

}  // namespace semnav
