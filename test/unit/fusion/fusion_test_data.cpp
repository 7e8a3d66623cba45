// SPDX-License-Identifier: MIT
#include "fusion_test_data.h"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstring>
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

/// The whole text of a gzip file (gzread passes a plain file through unchanged).
std::string readGzip(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open test data " + path + ": " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  int code = Z_OK;
  const std::string error = n < 0 ? gzerror(f, &code) : "";
  gzclose(f);
  if (n < 0) throw std::runtime_error("test data " + path + ": corrupt gzip stream (" + error + ")");
  if (text.empty()) throw std::runtime_error("test data " + path + " is empty");
  return text;
}

/// A CSV file of test/data/imu/ read row by row; errors name the file and the row.
class CsvReader {
 public:
  explicit CsvReader(const std::string& relative) : path_(imuDataPath(relative)), in_(readGzip(path_)) {
    std::string line;
    std::getline(in_, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    header_ = splitCsv(line);
  }
  /// Next row's cells; false at the end of the file.
  bool next(std::vector<std::string>& cells) {
    std::string line;
    if (!std::getline(in_, line)) return false;
    ++row_;
    cells = splitCsv(line);
    return true;
  }
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return i;
    throw std::runtime_error(path_ + ": no column " + name);
  }
  /// Number in a cell (an empty cell is NaN).
  double number(const std::string& cell) const {
    if (cell.empty()) return std::nan("");
    try {
      return std::stod(cell);
    } catch (const std::exception&) {
      throw std::runtime_error(where() + ": not a number: '" + cell + "'");
    }
  }
  std::string where() const { return path_ + " row " + std::to_string(row_); }

 private:
  std::string path_;
  std::istringstream in_;
  std::vector<std::string> header_;
  int row_ = 0;
};

}  // namespace

std::string imuDataPath(const std::string& relative) {
  return std::string(SOILBIN_SOURCE_DIR) + "/test/data/imu/" + relative;
}

BroadEpisode loadBroadEpisode(int episode) {
  CsvReader csv("broad/broad14_episode" + std::to_string(episode) + ".csv.gz");
  BroadEpisode e;
  std::vector<std::string> c;
  while (csv.next(c)) {
    if (c.empty() || (c.size() == 1 && c[0].empty())) continue;
    if (c.size() < 14) throw std::runtime_error(csv.where() + ": " + std::to_string(c.size()) + " cells, 14 needed");
    ImuMeasurement m;
    m.time_s = csv.number(c[0]);
    m.gyro_radps = {csv.number(c[1]), csv.number(c[2]), csv.number(c[3])};
    m.accel_mps2 = {csv.number(c[4]), csv.number(c[5]), csv.number(c[6])};
    e.imu.push_back(m);
    e.omc_position_m.emplace_back(csv.number(c[7]), csv.number(c[8]), csv.number(c[9]));
    e.omc_q_ws.emplace_back(csv.number(c[10]), csv.number(c[11]), csv.number(c[12]), csv.number(c[13]));
  }
  return e;
}

std::vector<ImuMeasurement> loadXioCsv(const std::string& relative) {
  CsvReader csv(relative);
  const double deg = M_PI / 180.0;
  std::vector<ImuMeasurement> out;
  std::vector<std::string> c;
  while (csv.next(c)) {
    if (c.empty() || (c.size() == 1 && c[0].empty())) continue;
    if (c.size() < 7) throw std::runtime_error(csv.where() + ": " + std::to_string(c.size()) + " cells, 7 needed");
    ImuMeasurement m;
    m.time_s = csv.number(c[0]);
    m.gyro_radps = Eigen::Vector3d(csv.number(c[1]), csv.number(c[2]), csv.number(c[3])) * deg;
    m.accel_mps2 = Eigen::Vector3d(csv.number(c[4]), csv.number(c[5]), csv.number(c[6])) * kStandardGravity;
    out.push_back(m);
  }
  return out;
}

std::vector<ImuMeasurement> loadAirbrakesCsv(const std::string& relative) {
  CsvReader csv(relative);
  const std::size_t it = csv.column("timestamp");
  const std::size_t ia = csv.column("scaledAccelX");
  const std::size_t ig = csv.column("scaledGyroX");
  std::vector<ImuMeasurement> out;
  std::vector<std::string> c;
  long long t0_ns = 0;
  bool first = true;
  while (csv.next(c)) {
    if (c.size() <= ig + 2 || c[ia].empty()) continue;  // estimator rows carry no raw sample
    long long ns = 0;
    try {
      ns = std::stoll(c[it]);
    } catch (const std::exception&) {
      throw std::runtime_error(csv.where() + ": bad timestamp '" + c[it] + "'");
    }
    if (first) t0_ns = ns;
    first = false;
    ImuMeasurement m;
    m.time_s = static_cast<double>(ns - t0_ns) * 1e-9;
    m.accel_mps2 =
        Eigen::Vector3d(csv.number(c[ia]), csv.number(c[ia + 1]), csv.number(c[ia + 2])) * kStandardGravity;
    m.gyro_radps = Eigen::Vector3d(csv.number(c[ig]), csv.number(c[ig + 1]), csv.number(c[ig + 2]));
    out.push_back(m);
  }
  return out;
}

}  // namespace soilbin_twin::fusion::testdata
