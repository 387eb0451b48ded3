// `semnav nav DRIVE -o RUN [--gate off|mode|bayes] [--noise N.yaml --seed S] [--config C]`:
// the paper's feature-tracking perspective (odometry, no map, no GPS) on a recorded drive.
// Wires the drive into nav: reads it, applies the segmentation-noise model to the ground-truth
// labels frame by frame (sim/segmentation; perfect labels without --noise), merges camera
// frames and IMU samples by time and streams them through VisualInertialOdometry, started
// from the drive's first ground-truth state (nav never reads truth itself; eval passes it).
// Writes into RUN, each file atomically: trajectory.tum, trajectory.csv (EuRoC states, every
// frame), gate_log.csv, track_observations.csv (for eval's gate precision/recall),
// summary.json (drive, status, counts, timings) and config.yaml (effective config).

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

#include <GeographicLib/NormalGravity.hpp>
#include <nlohmann/json.hpp>

#include "eval/cli/app.h"
#include "eval/cli/progress.h"
#include "eval/metrics/trajectory_metrics.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"
#include "nav/core/time.h"
#include "nav/odometry/visual_inertial_odometry.h"
#include "sim/drive/drive_reader.h"
#include "sim/segmentation/segmentation_noise.h"

namespace semnav::cli {
namespace {

struct NavArgs {
  std::string drive, output, map, gate, noise, config;
  std::uint64_t seed = 0;
};

// Normal gravity (WGS84) at the drive's geo-reference: the first GPS fix's latitude and
// height, else a "geo_reference" object {lat, h} anywhere in the manifest.
std::optional<Eigen::Vector3d> FindGravity(const sim::Drive& drive) {
  std::optional<std::pair<double, double>> lat_h;
  for (const GpsFix& f : drive.gps) {
    if (f.fix_type != GpsFixType::kNone) {
      lat_h = {f.lat_deg, f.h_m};
      break;
    }
  }
  if (!lat_h) {
    const std::function<void(const nlohmann::json&)> search = [&](const nlohmann::json& j) {
      if (lat_h || !j.is_object()) return;
      for (const auto& [key, value] : j.items()) {
        if (key == "geo_reference" && value.is_object() && value.contains("lat") &&
            value["lat"].is_number()) {
          lat_h = {value["lat"].get<double>(),
                   value.contains("h") && value["h"].is_number() ? value["h"].get<double>() : 0.0};
          return;
        }
        search(value);
      }
    };
    search(drive.manifest);
  }
  if (!lat_h) return std::nullopt;
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_h->first, lat_h->second, gamma_north, gamma_up);
  return Eigen::Vector3d(0.0, gamma_north, gamma_up);
}

nlohmann::json StatsJson(const std::vector<double>& values) {
  const eval::ErrorStats s = eval::ComputeStats(values);
  return {{"count", s.count}, {"median", s.median}, {"p90", s.p90}, {"mean", s.mean}, {"max", s.max}};
}

void RunNav(const NavArgs& args, const Context& context) {
  if (!args.map.empty()) {
    throw InternalError("'nav --map' (GPS-denied navigation against a map) is not implemented yet");
  }
  ConfigDocument doc = args.config.empty() ? ConfigDocument::Empty()
                                           : ConfigDocument::FromFile(args.config);
  doc.ApplyOverrides(context.Overrides());
  OdometryOptions options = ReadOdometryOptions(doc);
  if (!args.gate.empty()) {
    for (const auto& entry : EnumNames(GatePolicy{})) {
      if (entry.name == args.gate) options.gate.policy = entry.value;
    }
  }
  options.Validate();

  std::optional<sim::SegmentationNoise> noise;
  std::string noise_name = "none";
  if (!args.noise.empty()) {
    const auto noise_options =
        ReadOptions<sim::SegmentationNoiseOptions>(ConfigDocument::FromFile(args.noise));
    noise.emplace(noise_options, args.seed);
    noise_name = noise_options.name;
  }

  const std::filesystem::path drive_root = std::filesystem::absolute(args.drive).lexically_normal();
  const sim::Drive drive = sim::ReadDrive(drive_root);
  if (drive.truth.empty()) throw InputError(args.drive + ": the drive has no ground truth to start from");
  if (drive.frames.empty()) throw InputError(args.drive + ": the drive has no camera frames");
  const std::optional<Eigen::Vector3d> gravity = FindGravity(drive);
  if (!gravity) {
    throw InputError(args.drive + ": no geo-reference for gravity (no GPS fix and no "
                     "manifest geo_reference)");
  }
  const bool have_instances =
      std::filesystem::is_directory(drive.root / "mav0" / "instance0" / "data");

  const StampedState& first = drive.truth.front();
  NavState reference;
  reference.t_ns = first.t_ns;
  reference.world_from_body = first.world_from_body;
  reference.v_in_world_m_s = first.v_world_m_s;
  reference.gyro_bias_rad_s = first.gyro_bias_rad_s;
  reference.accel_bias_m_s2 = first.accel_bias_m_s2;
  const NavState initial = InitialStateFrom(reference, options.initialization);

  CameraRig rig{drive.camera.camera, drive.camera.body_from_cam};
  VisualInertialOdometry vio(options, rig, *gravity, initial);
  const auto start = std::chrono::steady_clock::now();
  double io_ms = 0.0;
  Progress progress("frames", static_cast<std::int64_t>(drive.frames.size()), context.global.quiet);
  // Merge by time; at equal stamps IMU first, so a frame sees the inertial data up to its stamp.
  std::size_t k_imu = 0;
  for (std::size_t i = 0; i < drive.frames.size(); ++i) {
    const std::int64_t t = drive.frames[i].t_ns;
    while (k_imu < drive.imu.size() && drive.imu[k_imu].t_ns <= t) vio.AddEvent(drive.imu[k_imu++]);
    const auto io_start = std::chrono::steady_clock::now();
    CameraFrame frame;
    frame.t_ns = t;
    frame.image = sim::ReadFrameImage(drive, i);
    Image8 gt = sim::ReadFrameLabels(drive, i);
    if (noise) {
      const Image16 instances = have_instances ? sim::ReadFrameInstances(drive, i) : Image16();
      frame.labels = noise->Apply(gt, instances, static_cast<std::int64_t>(i));
    } else {
      frame.labels = std::move(gt);
    }
    io_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - io_start).count();
    vio.AddEvent(std::move(frame));
    progress.Update(static_cast<std::int64_t>(i + 1));
  }
  while (k_imu < drive.imu.size()) vio.AddEvent(drive.imu[k_imu++]);
  progress.Finish();
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const OdometryResult result = vio.Result();

  const std::filesystem::path run(args.output);
  WriteFileAtomic(run / "trajectory.tum", FormatTum(result.Poses()));
  WriteFileAtomic(run / "trajectory.csv", FormatEurocStates(result.States()));
  WriteGateLog(run / "gate_log.csv", result.gate_log);
  WriteFileAtomic(run / "track_observations.csv", FormatTrackObservations(result.track_observations));
  WriteFileAtomic(run / "config.yaml", EffectiveConfigYaml(options));

  std::vector<double> frontend, estimator, per_frame, keyframe_estimator;
  for (const OdometryFrame& f : result.frames) {
    frontend.push_back(f.frontend_ms);
    estimator.push_back(f.estimator_ms);
    per_frame.push_back(f.frontend_ms + f.estimator_ms);
    if (f.is_keyframe) keyframe_estimator.push_back(f.estimator_ms);
  }
  const OdometryCounters& c = result.counters;
  nlohmann::json summary;
  summary["drive"] = drive_root.string();
  summary["perspective"] = "tracking";
  summary["status"] = std::string(Name(result.status));
  summary["message"] = result.message;
  summary["gate_policy"] = std::string(EnumNames(GatePolicy{})[static_cast<int>(options.gate.policy)].name);
  summary["noise"] = args.noise.empty() ? nlohmann::json(nullptr)
                                        : nlohmann::json(std::filesystem::absolute(args.noise).lexically_normal().string());
  summary["noise_name"] = noise_name;
  summary["seed"] = args.seed;
  summary["counts"] = {
      {"frames", c.frames}, {"keyframes", c.keyframes}, {"frames_dropped", c.frames_dropped},
      {"frame_gaps", c.frame_gaps}, {"imu_samples", c.imu_samples}, {"imu_dropped", c.imu_dropped},
      {"imu_gaps", c.imu_gaps}, {"gps_ignored", c.gps_ignored},
      {"events_before_start", c.events_before_start}, {"tracking_lost", c.tracking_lost},
      {"smoother_ok", c.smoother_ok}, {"smoother_imu_only", c.smoother_imu_only},
      {"smoother_no_convergence", c.smoother_no_convergence},
      {"smoother_solver_failed", c.smoother_solver_failed}, {"smoother_rejected", c.smoother_rejected},
      {"observations", c.observations}, {"usable_observations", c.usable_observations},
      {"tracks", c.tracks}, {"tracks_accepted", c.tracks_accepted},
      {"tracks_rejected", c.tracks_rejected}, {"tracks_undecided", c.tracks_undecided},
      {"tracks_frozen", c.tracks_frozen}};
  // Wall-clock figures: the only part of the outputs that differs between identical runs.
  summary["timings"] = {{"frontend_ms", StatsJson(frontend)},
                        {"estimator_ms", StatsJson(estimator)},
                        {"keyframe_estimator_ms", StatsJson(keyframe_estimator)},
                        {"per_frame_ms", StatsJson(per_frame)},
                        {"frame_io_ms_total", io_ms},
                        {"total_s", total_s}};
  WriteFileAtomic(run / "summary.json", summary.dump(2) + "\n");
  if (!context.global.quiet) {
    std::cerr << "nav: " << summary["status"].get<std::string>() << " (" << result.message
              << "); per-frame median " << eval::Percentile(per_frame, 50) << " ms; wrote "
              << run.string() << "\n";
  }
}

}  // namespace

void RegisterNavCommand(CLI::App& app, Context& context) {
  NavArgs& a = context.Hold<NavArgs>();
  CLI::App* nav = AddCommand(app, "nav", "Run the navigation system on a drive (odometry without --map)");
  nav->add_option("drive", a.drive, "Drive folder")->required();
  nav->add_option("--map", a.map, "Landmark map (GPS-denied navigation); none = odometry");
  nav->add_option("-o,--output", a.output, "Run folder")->required();
  nav->add_option("--gate", a.gate, "off | mode | bayes (overrides gate.policy)")
      ->check(CLI::IsMember({"off", "mode", "bayes"}));
  nav->add_option("--noise", a.noise, "Segmentation noise config (configs/noise/*.yaml); none = perfect labels");
  nav->add_option("--seed", a.seed, "Noise seed");
  nav->add_option("--config", a.config, "Odometry config (configs/odometry/default.yaml); none = defaults");
  nav->callback([&a, &context] { RunNav(a, context); });
}

}  // namespace semnav::cli
