// `semnav drive CONFIG -o DIR [--resume] [--export-labels] [--json]`: records a simulated
// drive (sim/drive/drive_generator.h) into a EuRoC-layout folder. SIGINT (Ctrl-C) and SIGTERM
// stop after the frames in flight and leave a folder that `--resume` completes; the command
// then exits with 130. Progress goes to stderr; the summary (or one JSON object) to stdout.

#include <csignal>
#include <chrono>
#include <iostream>

#include <nlohmann/json.hpp>

#include "eval/cli/app.h"
#include "eval/cli/progress.h"
#include "eval/doctor/doctor.h"
#include "sim/drive/drive_generator.h"

namespace semnav::cli {
namespace {

constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop_requested{false};

extern "C" void OnStopSignal(int) { g_stop_requested.store(true); }

// SIGINT and SIGTERM request a stop while an instance lives; the previous handlers return
// with it (also when the drive throws).
class StopSignals {
 public:
  StopSignals()
      : previous_int_(std::signal(SIGINT, OnStopSignal)),
        previous_term_(std::signal(SIGTERM, OnStopSignal)) {}
  ~StopSignals() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

struct DriveArgs {
  std::string config, output;
  bool resume = false, export_labels = false, json = false;
};

nlohmann::json Versions() {
  nlohmann::json v;
  v["semnav"] = SemnavVersion();
  for (const auto& dep : DependencyVersions()) v[dep.name] = dep.version;
  return v;
}

void RunDrive(const DriveArgs& args, Context& context) {
  std::vector<ConfigOverride> overrides = context.Overrides();
  if (args.export_labels) overrides.push_back(ParseConfigOverride("output.export_labels=true"));
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuSeconds();
  const sim::DriveSetup setup = sim::PrepareDrive(args.config, overrides);

  Progress progress("frames", setup.options.NumFrames(), context.global.quiet || args.json);
  sim::DriveRunOptions run;
  run.resume = args.resume;
  run.stop = &g_stop_requested;
  run.on_frame = [&progress](std::int64_t done, std::int64_t) { progress.Update(done); };
  run.versions = Versions();
  const sim::DriveResult result = [&] {
    g_stop_requested.store(false);
    const StopSignals signals;
    return sim::GenerateDrive(setup, args.output, run);
  }();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!result.complete) {
    std::cerr << "semnav: interrupted after " << result.frames_kept + result.frames_rendered << " of "
              << result.frames << " frames; continue with: semnav drive " << args.config << " -o "
              << args.output << " --resume\n";
    context.exit_code = kExitInterrupted;
    return;
  }
  progress.Finish();
  const double fps = seconds > 0 ? static_cast<double>(result.frames_rendered) / seconds : 0.0;
  const double cpu_s = ProcessCpuSeconds() - cpu0;
  const double cpu_ms_per_frame =
      result.frames_rendered > 0 ? 1e3 * cpu_s / static_cast<double>(result.frames_rendered) : 0.0;
  if (args.json) {
    nlohmann::json j;
    j["output"] = args.output;
    j["frames"] = result.frames;
    j["frames_rendered"] = result.frames_rendered;
    j["frames_kept"] = result.frames_kept;
    j["imu_samples"] = result.imu_samples;
    j["gps_fixes"] = result.gps_fixes;
    j["wheel_samples"] = result.wheel_samples;
    j["trajectory_length_m"] = result.trajectory_length_m;
    j["seconds"] = seconds;
    j["frames_per_s"] = fps;
    j["cpu_s"] = cpu_s;
    j["cpu_ms_per_frame"] = cpu_ms_per_frame;
    std::cout << j.dump() << "\n";
  } else if (!context.global.quiet) {
    std::cout << "wrote " << args.output << ": " << result.frames << " frames (" << result.frames_rendered
              << " rendered, " << result.frames_kept << " kept), " << result.imu_samples
              << " IMU samples, " << result.gps_fixes << " GPS fixes, " << result.wheel_samples
              << " wheel samples, "
              << static_cast<int>(result.trajectory_length_m) << " m driven, " << seconds << " s ("
              << fps << " frames/s incl. setup, encoding and writing; " << cpu_ms_per_frame
              << " ms CPU per frame)\n";
  }
}

}  // namespace

void RegisterDriveCommand(CLI::App& app, Context& context) {
  DriveArgs& args = context.Hold<DriveArgs>();
  CLI::App* cmd = AddCommand(app, "drive", "Record a simulated drive (EuRoC layout)");
  cmd->add_option("config", args.config, "Drive config (YAML), e.g. configs/drives/winter_morning.yaml")
      ->required();
  cmd->add_option("-o,--output", args.output, "Drive folder")->required();
  cmd->add_flag("--resume", args.resume, "Continue an interrupted drive in the same folder");
  cmd->add_flag("--export-labels", args.export_labels,
                "Also write the noisy predicted labels (mav0/seg0/data)");
  cmd->add_flag("--json", args.json, "Print one JSON object");
  cmd->callback([&args, &context] { RunDrive(args, context); });
}

}  // namespace semnav::cli
