#include "sim/drive/drive_reader.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "nav/core/csv.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"
#include "nav/core/sha256.h"
#include "sim/drive/drive_folder.h"

namespace semnav::sim {
namespace {

constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 30;
constexpr std::size_t kMaxImageBytes = std::size_t{64} << 20;
constexpr double kMaxWheelSpeedMS = 200.0;  // no road vehicle is faster [m/s]

std::string Read(const std::filesystem::path& path, std::size_t cap) {
  return ReadFileCapped(path, cap);
}

template <typename Pixel>
Image<Pixel> DecodePng(const std::string& bytes, const std::string& source, int width,
                       int height, OIIO::TypeDesc type) {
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

std::filesystem::path FramePath(const Drive& drive, const char* stream, std::size_t i) {
  SEMNAV_CHECK_LT(i, drive.frames.size());
  return drive.root / "mav0" / stream / "data" / drive.frames[i].filename;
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

Drive ReadDrive(const std::filesystem::path& root, const DriveReadOptions& options) {
  Drive d;
  d.root = root;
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
  if (options.verify_hashes) {
    if (!d.manifest.contains("files") || !d.manifest["files"].is_object()) {
      throw InputError(manifest_path.string() + ": no 'files' object");
    }
    for (const auto& [path, hash] : d.manifest["files"].items()) {
      if (Sha256Hex(Read(root / path, kMaxCsvBytes)) != hash.get<std::string>()) {
        throw InputError((root / path).string() + ": content does not match the manifest's sha256");
      }
    }
  }
  const auto mav0 = root / "mav0";
  const auto sensor_path = mav0 / "cam0" / "sensor.yaml";
  d.camera = ParseCameraSensorYaml(Read(sensor_path, 1 << 20), sensor_path.string());

  const auto cam_csv = mav0 / "cam0" / "data.csv";
  const std::string cam_text = Read(cam_csv, kMaxCsvBytes);
  for (const CsvRow& row : ParseCsv(cam_text, cam_csv.string())) {
    row.ExpectSize(2);
    DriveFrame f{row.Int(0), std::string(row.Text(1))};
    RequireIncreasing(row, d.frames, f.t_ns);
    if (f.filename.find('/') != std::string::npos || f.filename.find("..") != std::string::npos) {
      row.Fail(1, "file name must be a plain name inside data/");
    }
    d.frames.push_back(std::move(f));
  }

  const auto imu_csv = mav0 / "imu0" / "data.csv";
  d.imu = ParseEurocImu(Read(imu_csv, kMaxCsvBytes), imu_csv.string());
  const auto gps_csv = mav0 / "gps0" / "data.csv";
  if (std::filesystem::exists(gps_csv)) d.gps = ParseGpsCsv(Read(gps_csv, kMaxCsvBytes), gps_csv.string());
  const auto wheel_csv = mav0 / "wheel0" / "data.csv";
  if (std::filesystem::exists(wheel_csv)) {
    d.wheel = ParseWheelCsv(Read(wheel_csv, kMaxCsvBytes), wheel_csv.string());
  }
  const auto gt_csv = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (std::filesystem::exists(gt_csv)) {
    d.truth = ParseEurocStates(Read(gt_csv, kMaxCsvBytes), gt_csv.string());
  }
  return d;
}

Image8 ReadFrameImage(const Drive& drive, std::size_t i) {
  const auto path = FramePath(drive, "cam0", i);
  return DecodePng8(Read(path, kMaxImageBytes), path.string(), drive.camera.camera.width,
                    drive.camera.camera.height);
}

Image8 ReadFrameLabels(const Drive& drive, std::size_t i) {
  const auto path = FramePath(drive, "labels0", i);
  Image8 labels = DecodePng8(Read(path, kMaxImageBytes), path.string(), drive.camera.camera.width,
                             drive.camera.camera.height);
  for (std::uint8_t v : labels.data) {
    if (v >= 12 && v != 255) throw InputError(path.string() + ": label value " + std::to_string(v) + " is not a class index");
  }
  return labels;
}

Image16 ReadFrameInstances(const Drive& drive, std::size_t i) {
  const auto path = FramePath(drive, "instance0", i);
  return DecodePng16(Read(path, kMaxImageBytes), path.string(), drive.camera.camera.width,
                     drive.camera.camera.height);
}

}  // namespace semnav::sim
