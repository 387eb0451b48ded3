#include "sim/sensors/euroc_format.h"

#include <catch2/catch.hpp>

#include <sstream>

#include <yaml-cpp/yaml.h>

namespace semnav::sim {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST_CASE("EuRoC formats: IMU lines have the header's columns and round-trip exactly",
          "[format]") {
  ImuSample s;
  s.t_ns = 1'403'636'579'758'555'392;
  s.gyro_rad_s = Eigen::Vector3d(0.1, -2.5e-7, 1.0 / 3.0);
  s.accel_m_s2 = Eigen::Vector3d(9.80665, -0.0, 1e-300);
  const std::vector<std::string> header = Split(EurocImuCsvHeader());
  const std::vector<std::string> cells = Split(EurocImuCsvLine(s));
  REQUIRE(header.size() == 7u);
  REQUIRE(cells.size() == 7u);
  CHECK(header[0] == "#timestamp [ns]");
  CHECK(header[1] == "w_RS_S_x [rad s^-1]");
  CHECK(header[6] == "a_RS_S_z [m s^-2]");
  CHECK(cells[0] == "1403636579758555392");
  CHECK(cells[1] == "0.1");
  CHECK(std::stod(cells[3]) == s.gyro_rad_s.z());
  CHECK(std::stod(cells[4]) == s.accel_m_s2.x());
}

TEST_CASE("EuRoC formats: imu0/sensor.yaml carries the Kalibr noise keys", "[format]") {
  ImuNoiseOptions noise;
  noise.description = "test";
  noise.gyroscope.noise_density = 8.727e-5;
  noise.gyroscope.random_walk = 6.718e-6;
  noise.accelerometer.noise_density = 9.807e-4;
  noise.accelerometer.bias_model = BiasModel::kGaussMarkov;
  noise.accelerometer.gauss_markov_sigma = 4e-4;
  noise.accelerometer.correlation_time_s = 50.0;
  const YAML::Node yaml = YAML::Load(KalibrImuSensorYaml(noise, 100.0));
  CHECK(yaml["gyroscope_noise_density"].as<double>() == 8.727e-5);
  CHECK(yaml["gyroscope_random_walk"].as<double>() == 6.718e-6);
  CHECK(yaml["accelerometer_noise_density"].as<double>() == 9.807e-4);
  CHECK(yaml["accelerometer_random_walk"].as<double>() == Approx(4e-4 * std::sqrt(2.0 / 50.0)));
  CHECK(yaml["update_rate"].as<double>() == 100.0);
  CHECK(yaml["rate_hz"].as<double>() == 100.0);
  const YAML::Node t = yaml["T_BS"];
  REQUIRE(t["data"].size() == 16u);
  for (int i = 0; i < 16; ++i) CHECK(t["data"][i].as<double>() == (i % 5 == 0 ? 1.0 : 0.0));
}

TEST_CASE("EuRoC formats: GPS lines carry 9 covariance values and the fix type", "[format]") {
  GpsFix fix;
  fix.t_ns = 5'000'000'000;
  fix.lat_deg = 40.348612345678901;
  fix.lon_deg = -74.659412345678901;
  fix.h_m = 30.25;
  fix.cov_enu_m2 = Eigen::Vector3d(1e-4, 2e-4, 4e-4).asDiagonal();
  fix.cov_enu_m2(0, 1) = fix.cov_enu_m2(1, 0) = 1e-5;
  fix.fix_type = GpsFixType::kRtkFixed;
  const std::vector<std::string> header = Split(GpsCsvHeader());
  const std::vector<std::string> cells = Split(GpsCsvLine(fix));
  REQUIRE(header.size() == 14u);
  REQUIRE(cells.size() == 14u);
  CHECK(header.front() == "#timestamp [ns]");
  CHECK(header.back() == "fix_type");
  CHECK(std::stod(cells[1]) == fix.lat_deg);
  CHECK(std::stod(cells[2]) == fix.lon_deg);
  CHECK(std::stod(cells[5]) == 1e-5);  // cov_en
  CHECK(std::stod(cells[12]) == 4e-4);
  CHECK(cells[13] == "5");
}

TEST_CASE("EuRoC formats: wheel lines carry the stamp and the speed, round-tripping exactly",
          "[format]") {
  CHECK(WheelCsvHeader() == "#timestamp [ns],speed [m s^-1]");
  const std::vector<std::string> header = Split(WheelCsvHeader());
  REQUIRE(header.size() == 2u);
  for (const double speed : {8.25, 0.1, -0.37, 1.0 / 3.0, 13.899999999999999, 0.0, 1e-7}) {
    const WheelSpeedSample s{1'403'636'579'758'555'392, speed};
    const std::string line = WheelCsvLine(s);
    const std::vector<std::string> cells = Split(line);
    REQUIRE(cells.size() == 2u);
    CHECK(cells[0] == "1403636579758555392");
    CHECK(cells[1] == FormatDouble(speed));
    CHECK(std::stod(cells[1]) == speed);  // lossless
    CHECK(line.find('\n') == std::string::npos);
  }
  CHECK(WheelCsvLine({20'000'000, 8.25}) == "20000000,8.25");
  CHECK(WheelCsvLine({0, -0.5}) == "0,-0.5");
  CHECK(WheelCsvLine({40'000'000, 0.0}) == "40000000,0");
}

TEST_CASE("EuRoC formats: wheel0/sensor.yaml carries the nominal odometer model", "[format]") {
  WheelOdometerOptions options;
  options.rate_hz = 50.0;
  options.noise_sigma_m_s = 0.03;
  options.scale_factor_sigma = 0.004;
  options.resolution_m_s = 0.01;
  const YAML::Node yaml = YAML::Load(WheelSensorYaml(options));
  CHECK(yaml["sensor_type"].as<std::string>() == "wheel_odometer");
  CHECK_FALSE(yaml["comment"].as<std::string>().empty());
  CHECK(yaml["rate_hz"].as<double>() == 50.0);
  CHECK(yaml["noise_sigma_m_s"].as<double>() == 0.03);
  CHECK(yaml["scale_factor_sigma"].as<double>() == 0.004);
  CHECK(yaml["resolution_m_s"].as<double>() == 0.01);
  CHECK(yaml.size() == 6u);  // the drawn scale-factor error is not revealed
}

}  // namespace
}  // namespace semnav::sim
