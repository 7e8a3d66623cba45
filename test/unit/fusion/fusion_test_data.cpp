// SPDX-License-Identifier: MIT
#include "fusion_test_data.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soilbin_twin::fusion::testdata {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double toNumber(const std::string& c) {
  if (c.empty()) return std::nan("");
  return std::stod(c);
}

std::ifstream openData(const std::string& relative, std::vector<std::string>& header) {
  const std::string path = imuDataPath(relative);
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open test data " + path);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  header = splitCsv(line);
  return in;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("test data: no column " + name);
}

}  // namespace

std::string imuDataPath(const std::string& relative) {
  return std::string(SOILBIN_SHARED_DIR) + "/data/imu/" + relative;
}

BroadEpisode loadBroadEpisode(int episode) {
  std::vector<std::string> header;
  auto in = openData("broad/broad14_episode" + std::to_string(episode) + ".csv", header);
  BroadEpisode e;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto c = splitCsv(line);
    if (c.size() < 14) throw std::runtime_error("BROAD episode: short row");
    ImuMeasurement m;
    m.time_s = toNumber(c[0]);
    m.gyro_radps = {toNumber(c[1]), toNumber(c[2]), toNumber(c[3])};
    m.accel_mps2 = {toNumber(c[4]), toNumber(c[5]), toNumber(c[6])};
    e.imu.push_back(m);
    e.omc_position_m.emplace_back(toNumber(c[7]), toNumber(c[8]), toNumber(c[9]));
    e.omc_q_ws.emplace_back(toNumber(c[10]), toNumber(c[11]), toNumber(c[12]), toNumber(c[13]));
  }
  return e;
}

std::vector<ImuMeasurement> loadXioCsv(const std::string& relative) {
  std::vector<std::string> header;
  auto in = openData(relative, header);
  const double deg = M_PI / 180.0;
  std::vector<ImuMeasurement> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto c = splitCsv(line);
    if (c.size() < 7) throw std::runtime_error("x-io csv: short row");
    ImuMeasurement m;
    m.time_s = toNumber(c[0]);
    m.gyro_radps = Eigen::Vector3d(toNumber(c[1]), toNumber(c[2]), toNumber(c[3])) * deg;
    m.accel_mps2 = Eigen::Vector3d(toNumber(c[4]), toNumber(c[5]), toNumber(c[6])) * kStandardGravity;
    out.push_back(m);
  }
  return out;
}

std::vector<ImuMeasurement> loadAirbrakesCsv(const std::string& relative) {
  std::vector<std::string> header;
  auto in = openData(relative, header);
  const std::size_t it = column(header, "timestamp");
  const std::size_t ia = column(header, "scaledAccelX");
  const std::size_t ig = column(header, "scaledGyroX");
  std::vector<ImuMeasurement> out;
  std::string line;
  long long t0_ns = 0;
  bool first = true;
  while (std::getline(in, line)) {
    const auto c = splitCsv(line);
    if (c.size() <= ig + 2 || c[ia].empty()) continue;
    const long long ns = std::stoll(c[it]);
    if (first) t0_ns = ns;
    first = false;
    ImuMeasurement m;
    m.time_s = static_cast<double>(ns - t0_ns) * 1e-9;
    m.accel_mps2 =
        Eigen::Vector3d(toNumber(c[ia]), toNumber(c[ia + 1]), toNumber(c[ia + 2])) * kStandardGravity;
    m.gyro_radps = Eigen::Vector3d(toNumber(c[ig]), toNumber(c[ig + 1]), toNumber(c[ig + 2]));
    out.push_back(m);
  }
  return out;
}

}  // namespace soilbin_twin::fusion::testdata
