#include "sim/drive/drive_reader.h"

#include <cmath>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "nav/core/config.h"
#include "nav/core/csv.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"
#include "nav/core/sha256.h"
#include "scenes/png_decode.h"
#include "sim/drive/drive_folder.h"

namespace semnav::sim {
namespace {

constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 30;
constexpr std::size_t kMaxImageBytes = std::size_t{64} << 20;
constexpr double kMaxWheelSpeedMS = 200.0;  // no road vehicle is faster [m/s]

std::string Read(const std::filesystem::path& path, std::size_t cap) {
  return ReadFileCapped(path, cap);
}

// The frames, labels and ids the drive writer makes (plain grey PNGs of the expected size and
// depth) are decoded by scenes::DecodeGreyPng, faster than OpenImageIO's libpng reader
// (docs/performance.md, "Reading drives"); any other PNG goes to OpenImageIO, which converts
// what it can and names what does not match.
template <typename Pixel>
Image<Pixel> DecodePng(const std::string& bytes, const std::string& source, int width,
                       int height, OIIO::TypeDesc type) {
  const scenes::PngHeader header = scenes::ReadPngHeader(bytes, source);
  if (header.IsPlainGrey() && header.width == width && header.height == height &&
      header.bit_depth == 8 * static_cast<int>(sizeof(Pixel))) {
    Image<Pixel> image(width, height);
    scenes::DecodeGreyPng(bytes, source, image.data.data(), image.data.size() * sizeof(Pixel));
    return image;
  }
  OIIO::Filesystem::IOMemReader proxy(const_cast<char*>(bytes.data()), bytes.size());
  auto in = OIIO::ImageInput::create("png");
  if (!in) throw InternalError("OpenImageIO has no PNG reader");
  in->set_ioproxy(&proxy);
  OIIO::ImageSpec spec;
  if (bytes.size() < 8 || bytes.compare(1, 3, "PNG") != 0 || !in->open(source, spec)) {
    throw InputError(source + ": not a readable PNG");
  }
  if (spec.nchannels != 1 || spec.width != width || spec.height != height ||
      spec.format.size() != sizeof(Pixel)) {
    throw InputError(source + ": expected a " + std::to_string(width) + "x" +
                     std::to_string(height) + " one-channel " + std::to_string(8 * sizeof(Pixel)) +
                     "-bit PNG, got " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) + " " +
                     spec.format.c_str());
  }
  Image<Pixel> image(width, height);
  if (!in->read_image(0, 0, 0, 1, type, image.data.data())) {
    throw InputError(source + ": corrupt PNG data: " + in->geterror());
  }
  in->close();
  return image;
}

// Rows of every stream must be strictly increasing in time (column 1).
template <typename Stamped>
void RequireIncreasing(const CsvRow& row, const std::vector<Stamped>& previous, std::int64_t t_ns) {
  if (!previous.empty() && t_ns <= previous.back().t_ns) {
    row.Fail(0, "timestamps must be strictly increasing");
  }
}

// mav0/<stream>/data/<t_ns><ext> of frame i: the streams without a data.csv of their own
// (depth0, sun0) are named by cam0's stamps.
std::string StampPath(const Drive& drive, const char* stream, std::size_t i, const char* ext) {
  SEMNAV_CHECK_LT(i, drive.frames.size());
  return std::string("mav0/") + stream + "/data/" + std::to_string(drive.frames[i].t_ns) + ext;
}

std::string FramePath(const Drive& drive, const char* stream, std::size_t i) {
  SEMNAV_CHECK_LT(i, drive.frames.size());
  return std::string("mav0/") + stream + "/data/" + drive.frames[i].filename;
}

// The sha256 the manifest lists for `relative_path` must be that of `bytes`. The bytes are
// the ones the caller goes on to parse or decode, so nothing is read twice.
void CheckAgainstManifest(const Drive& drive, const std::string& relative_path,
                          std::string_view bytes) {
  const std::string where = (drive.root / relative_path).string();
  if (!drive.manifest.is_object() || !drive.manifest.contains("files") ||
      !drive.manifest["files"].is_object()) {
    throw InputError(where + ": the drive's manifest has no 'files' sha256 to check it against "
                     "(--no-verify reads it anyway)");
  }
  const nlohmann::json& files = drive.manifest["files"];
  const auto it = files.find(relative_path);
  if (it == files.end()) {
    throw InputError(where + ": not listed in the manifest's files (added after the drive was "
                     "recorded; --no-verify reads it anyway)");
  }
  if (!it->is_string() || Sha256Hex(bytes) != it->get<std::string>()) {
    throw InputError(where + ": content does not match the manifest's sha256 (the file was "
                     "changed or cut; --no-verify reads it anyway)");
  }
}

// rate_hz of a sensor.yaml [Hz]; 0 without the file or the key (the rate is then unknown and
// coverage checks estimate it from the stamps).
double SensorRateHz(const Drive& drive, const std::string& relative_path) {
  if (!std::filesystem::exists(drive.root / relative_path)) return 0.0;
  const std::string where = (drive.root / relative_path).string();
  const ConfigDocument doc =
      ConfigDocument::FromString(ReadDriveFile(drive, relative_path, 1 << 20), where);
  const YAML::Node node = doc.root().IsMap() ? doc.root()["rate_hz"] : YAML::Node();
  if (!node.IsDefined()) return 0.0;
  double rate_hz = 0.0;
  try {
    rate_hz = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": rate_hz: expected a number");
  }
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw InputError(where + ": rate_hz: expected a positive number of Hz");
  }
  return rate_hz;
}

}  // namespace

Image8 DecodePng8(const std::string& bytes, const std::string& source, int width, int height) {
  return DecodePng<std::uint8_t>(bytes, source, width, height, OIIO::TypeDesc::UINT8);
}

Image16 DecodePng16(const std::string& bytes, const std::string& source, int width, int height) {
  return DecodePng<std::uint16_t>(bytes, source, width, height, OIIO::TypeDesc::UINT16);
}

std::vector<ImuSample> ParseEurocImu(std::string_view text, std::string_view source) {
  std::vector<ImuSample> out;
  for (const CsvRow& row : ParseCsv(text, source)) {
    row.ExpectSize(7);
    ImuSample s;
    s.t_ns = row.Int(0);
    RequireIncreasing(row, out, s.t_ns);
    s.gyro_rad_s = {row.Double(1), row.Double(2), row.Double(3)};
    s.accel_m_s2 = {row.Double(4), row.Double(5), row.Double(6)};
    out.push_back(s);
  }
  return out;
}

std::vector<GpsFix> ParseGpsCsv(std::string_view text, std::string_view source) {
  std::vector<GpsFix> out;
  for (const CsvRow& row : ParseCsv(text, source)) {
    row.ExpectSize(14);
    GpsFix f;
    f.t_ns = row.Int(0);
    RequireIncreasing(row, out, f.t_ns);
    f.lat_deg = row.Double(1);
    f.lon_deg = row.Double(2);
    f.h_m = row.Double(3);
    if (std::abs(f.lat_deg) > 90.0) row.Fail(1, "latitude out of range");
    if (std::abs(f.lon_deg) > 180.0) row.Fail(2, "longitude out of range");
    for (int i = 0; i < 9; ++i) f.cov_enu_m2(i / 3, i % 3) = row.Double(4 + i);
    if ((f.cov_enu_m2 - f.cov_enu_m2.transpose()).norm() > 1e-9 * (1.0 + f.cov_enu_m2.norm()) ||
        f.cov_enu_m2.diagonal().minCoeff() < 0.0) {
      row.Fail(4, "covariance is not symmetric positive semi-definite");
    }
    const std::int64_t type = row.Int(13);
    if (type != 0 && type != 1 && type != 2 && type != 4 && type != 5) {
      row.Fail(13, "unknown fix type " + std::to_string(type));
    }
    f.fix_type = static_cast<GpsFixType>(type);
    out.push_back(f);
  }
  return out;
}

std::vector<WheelSpeedSample> ParseWheelCsv(std::string_view text, std::string_view source) {
  std::vector<WheelSpeedSample> out;
  for (const CsvRow& row : ParseCsv(text, source)) {
    row.ExpectSize(2);
    WheelSpeedSample s;
    s.t_ns = row.Int(0);
    RequireIncreasing(row, out, s.t_ns);
    s.speed_m_s = row.Double(1);
    if (std::abs(s.speed_m_s) > kMaxWheelSpeedMS) row.Fail(1, "speed out of range");
    out.push_back(s);
  }
  return out;
}

std::string ReadDriveFile(const Drive& drive, const std::string& relative_path,
                          std::size_t max_bytes) {
  std::string bytes = Read(drive.root / relative_path, max_bytes);
  if (drive.verify_hashes) CheckAgainstManifest(drive, relative_path, bytes);
  return bytes;
}

Drive ReadDrive(const std::filesystem::path& root, const DriveReadOptions& options) {
  Drive d;
  d.root = root;
  d.verify_hashes = options.verify_hashes;
  const auto manifest_path = root / kManifestName;
  if (!std::filesystem::is_directory(root)) throw InputError(root.string() + ": no such drive folder");
  if (std::filesystem::exists(manifest_path)) {
    const std::string text = Read(manifest_path, 64 << 20);
    try {
      d.manifest = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(manifest_path.string() + ": malformed JSON: " + e.what());
    }
  } else if (options.require_manifest) {
    throw InputError(root.string() + ": no manifest.json: the drive is incomplete (resume it)");
  }
  if (options.verify_hashes &&
      (!d.manifest.is_object() || !d.manifest.contains("files") || !d.manifest["files"].is_object())) {
    throw InputError(manifest_path.string() + ": no 'files' object with the sha256 to verify the "
                     "drive against (--no-verify reads it anyway)");
  }
  const std::string sensor_yaml = "mav0/cam0/sensor.yaml";
  d.camera = ParseCameraSensorYaml(ReadDriveFile(d, sensor_yaml, 1 << 20), (root / sensor_yaml).string());

  const std::string cam_csv = "mav0/cam0/data.csv";
  const std::string cam_text = ReadDriveFile(d, cam_csv, kMaxCsvBytes);
  for (const CsvRow& row : ParseCsv(cam_text, (root / cam_csv).string())) {
    row.ExpectSize(2);
    DriveFrame f{row.Int(0), std::string(row.Text(1))};
    RequireIncreasing(row, d.frames, f.t_ns);
    if (f.filename.find('/') != std::string::npos || f.filename.find("..") != std::string::npos) {
      row.Fail(1, "file name must be a plain name inside data/");
    }
    d.frames.push_back(std::move(f));
  }

  const std::string imu_csv = "mav0/imu0/data.csv";
  d.imu = ParseEurocImu(ReadDriveFile(d, imu_csv, kMaxCsvBytes), (root / imu_csv).string());
  d.imu_rate_hz = SensorRateHz(d, "mav0/imu0/sensor.yaml");
  const std::string gps_csv = "mav0/gps0/data.csv";
  if (std::filesystem::exists(root / gps_csv)) {
    d.has_gps = true;
    d.gps = ParseGpsCsv(ReadDriveFile(d, gps_csv, kMaxCsvBytes), (root / gps_csv).string());
    d.gps_rate_hz = SensorRateHz(d, "mav0/gps0/sensor.yaml");
  }
  const std::string wheel_csv = "mav0/wheel0/data.csv";
  if (std::filesystem::exists(root / wheel_csv)) {
    d.has_wheel = true;
    d.wheel = ParseWheelCsv(ReadDriveFile(d, wheel_csv, kMaxCsvBytes), (root / wheel_csv).string());
    d.wheel_rate_hz = SensorRateHz(d, "mav0/wheel0/sensor.yaml");
  }
  const std::string gt_csv = "mav0/state_groundtruth_estimate0/data.csv";
  if (std::filesystem::exists(root / gt_csv)) {
    d.truth = ParseEurocStates(ReadDriveFile(d, gt_csv, kMaxCsvBytes), (root / gt_csv).string());
  }
  return d;
}

std::optional<TruthCalibration> ReadTruthCalibration(const Drive& drive) {
  const std::string path = "truth/calibration.yaml";
  const bool listed = drive.manifest.contains("files") && drive.manifest["files"].contains(path);
  if (!listed && !std::filesystem::exists(drive.root / path)) return std::nullopt;
  return ReadOptions<TruthCalibration>(
      ConfigDocument::FromString(ReadDriveFile(drive, path, 1 << 20), (drive.root / path).string()));
}

CameraSensor TrueCameraSensor(const CameraSensor& believed,
                              const std::optional<TruthCalibration>& truth) {
  if (!truth) return believed;
  CameraSensor sensor = believed;
  const CameraCalibrationValues& c = truth->camera_true;
  PinholeRadtan& m = sensor.camera;
  m.fx = c.intrinsics[0], m.fy = c.intrinsics[1], m.cx = c.intrinsics[2], m.cy = c.intrinsics[3];
  m.k1 = c.distortion[0], m.k2 = c.distortion[1], m.p1 = c.distortion[2], m.p2 = c.distortion[3];
  sensor.body_from_cam = Rigid3d(Eigen::Quaterniond(c.T_BS.topLeftCorner<3, 3>()).normalized(),
                                 c.T_BS.topRightCorner<3, 1>());
  return sensor;
}

Image8 ReadFrameImage(const Drive& drive, std::size_t i) {
  const std::string path = FramePath(drive, "cam0", i);
  return DecodePng8(ReadDriveFile(drive, path, kMaxImageBytes), (drive.root / path).string(),
                    drive.camera.camera.width, drive.camera.camera.height);
}

Image8 ReadFrameLabels(const Drive& drive, std::size_t i) {
  const std::string path = FramePath(drive, "labels0", i);
  const std::string where = (drive.root / path).string();
  Image8 labels = DecodePng8(ReadDriveFile(drive, path, kMaxImageBytes), where,
                             drive.camera.camera.width, drive.camera.camera.height);
  for (std::uint8_t v : labels.data) {
    if (v >= 12 && v != 255) throw InputError(where + ": label value " + std::to_string(v) + " is not a class index");
  }
  return labels;
}

Image16 ReadFrameInstances(const Drive& drive, std::size_t i) {
  const std::string path = FramePath(drive, "instance0", i);
  return DecodePng16(ReadDriveFile(drive, path, kMaxImageBytes), (drive.root / path).string(),
                     drive.camera.camera.width, drive.camera.camera.height);
}

bool HasStream(const Drive& drive, const std::string& stream) {
  return std::filesystem::is_directory(drive.root / "mav0" / stream / "data");
}

bool HasDepth(const Drive& drive) { return HasStream(drive, "depth0"); }

bool HasSun(const Drive& drive) { return HasStream(drive, "sun0"); }

ImageF ReadFrameDepth(const Drive& drive, std::size_t i) {
  const std::string path = StampPath(drive, "depth0", i, ".exr");
  const std::string where = (drive.root / path).string();
  std::string bytes = ReadDriveFile(drive, path, kMaxImageBytes);
  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  auto in = OIIO::ImageInput::create("openexr");
  if (!in) throw InternalError("OpenImageIO has no OpenEXR reader");
  in->set_ioproxy(&proxy);
  OIIO::ImageSpec spec;
  if (!in->open(where, spec)) throw InputError(where + ": not a readable OpenEXR file");
  const int width = drive.camera.camera.width, height = drive.camera.camera.height;
  if (spec.nchannels != 1 || spec.width != width || spec.height != height) {
    throw InputError(where + ": expected a " + std::to_string(width) + "x" + std::to_string(height) +
                     " one-channel depth image, got " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + "x" + std::to_string(spec.nchannels));
  }
  ImageF depth(width, height);
  if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, depth.data.data())) {
    throw InputError(where + ": corrupt OpenEXR data: " + in->geterror());
  }
  in->close();
  return depth;
}

Image8 ReadFrameTruth8(const Drive& drive, const std::string& stream, std::size_t i) {
  const std::string path = StampPath(drive, stream.c_str(), i, ".png");
  return DecodePng8(ReadDriveFile(drive, path, kMaxImageBytes), (drive.root / path).string(),
                    drive.camera.camera.width, drive.camera.camera.height);
}

Image8 ReadFrameSun(const Drive& drive, std::size_t i) { return ReadFrameTruth8(drive, "sun0", i); }

Image8 ApplyDriveNoise(const Drive& drive, std::size_t i, const SegmentationNoise& noise,
                       const Image8& gt, const Image16& instances, const Image8* gray) {
  const auto frame = static_cast<std::int64_t>(i);
  if (!noise.options().difficulty.Enabled()) return noise.Apply(gt, instances, frame);
  const DifficultyOptions& d = noise.options().difficulty;
  std::optional<Image8> read_gray, sun, blur, cover;
  // A cue is read only when its factor is on and the drive has its stream.
  const auto read = [&](std::optional<Image8>& image, const char* stream, double factor) {
    if (factor > 1.0 && HasStream(drive, stream)) image = ReadFrameTruth8(drive, stream, i);
    return image ? &*image : nullptr;
  };
  if (!gray && d.exposure_factor > 1.0) gray = &read_gray.emplace(ReadFrameImage(drive, i));
  SegmentationCues cues{gray, nullptr, nullptr, nullptr};
  cues.sun = read(sun, "sun0", d.shadow_factor);
  cues.blur = read(blur, "blur0", d.blur_factor);
  cues.cover = read(cover, "cover0", d.surface_factor);
  return noise.Apply(gt, instances, frame, cues);
}

}  // namespace semnav::sim
