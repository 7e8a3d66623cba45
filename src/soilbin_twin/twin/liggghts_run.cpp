// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/liggghts_run.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "soilbin_twin/twin/liggghts_deck.h"

namespace soilbin_twin::twin {
namespace fs = std::filesystem;
namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// First line holding "ERROR" in `path` (LIGGGHTS writes "ERROR: ..." or "ERROR on proc N: ..."), or "".
std::string errorLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.find("ERROR") != std::string::npos) return line;
  return "";
}

std::string lastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p.string();
  }
  return "";
}

LiggghtsRunResult runLiggghts(const std::string& job_dir, int ranks) {
  if (ranks < 1) throw LiggghtsRunError(job_dir + ": ranks = " + std::to_string(ranks) + " must be >= 1");
  if (!fs::is_regular_file(fs::path(job_dir) / LiggghtsDeck::kInput))
    throw LiggghtsRunError(job_dir + ": no " + std::string(LiggghtsDeck::kInput) + " (write the deck first)");
  const std::string liggghts = findOnPath("liggghts");
  if (liggghts.empty())
    throw LiggghtsRunError(job_dir + ": 'liggghts' is not on PATH (Debian package liggghts, scripts/install_deps.sh)");
  std::string cmd = quoted(liggghts) + " " + liggghtsArguments();
  if (ranks > 1) {
    const std::string mpirun = findOnPath("mpirun");
    if (mpirun.empty())
      throw LiggghtsRunError(job_dir + ": 'mpirun' is not on PATH (Debian package openmpi-bin, scripts/install_deps.sh)");
    cmd = quoted(mpirun) + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " " + cmd;
  }
  LiggghtsRunResult r;
  r.log_path = (fs::path(job_dir) / LiggghtsDeck::kLogFile).string();
  r.screen_path = (fs::path(job_dir) / LiggghtsDeck::kScreenFile).string();
  const fs::path force = fs::path(job_dir) / LiggghtsDeck::kForceFile;
  std::error_code ec;
  fs::remove(force, ec);  // a stale file must not pass for this run's output
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(("cd " + quoted(job_dir) + " && " + cmd + " > " + LiggghtsDeck::kScreenFile + " 2>&1 < /dev/null").c_str());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string err = errorLine(r.screen_path);
  if (err.empty()) err = errorLine(r.log_path);
  const bool failed = status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  if (failed || !err.empty())
    throw LiggghtsRunError(job_dir + ": LIGGGHTS failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                           "): " + (err.empty() ? "last line: " + lastLine(r.screen_path) : err) + " (log " + r.log_path + ")");
  if (!fs::is_regular_file(force))
    throw LiggghtsRunError(job_dir + ": LIGGGHTS wrote no " + std::string(LiggghtsDeck::kForceFile) + "; last line of the log: " +
                           lastLine(r.log_path));
  return r;
}

std::vector<LiggghtsForceRow> readFinishedLiggghtsRun(const std::string& job_dir, int64_t expected_rows) {
  const fs::path dir(job_dir), log = dir / LiggghtsDeck::kLogFile, force = dir / LiggghtsDeck::kForceFile;
  const std::string log_line = fs::is_regular_file(log) ? "last line of " + log.string() + ": '" + lastLine(log.string()) + "'"
                                                        : "no " + std::string(LiggghtsDeck::kLogFile) + " there either";
  if (!fs::is_directory(dir)) throw LiggghtsRunError(job_dir + ": no such job folder");
  if (!fs::is_regular_file(force))
    throw LiggghtsRunError(job_dir + ": no " + std::string(LiggghtsDeck::kForceFile) +
                           " (LIGGGHTS has not run in this folder, or the file was not copied back); " + log_line);
  std::string err = errorLine((dir / LiggghtsDeck::kScreenFile).string());
  if (err.empty()) err = errorLine(log.string());
  if (!err.empty()) throw LiggghtsRunError(job_dir + ": LIGGGHTS failed: " + err + " (log " + log.string() + ")");
  if (!fs::is_regular_file(log))
    throw LiggghtsRunError(job_dir + ": no " + std::string(LiggghtsDeck::kLogFile) + " (copy it back with " +
                           LiggghtsDeck::kForceFile + ": it shows that the run finished)");
  bool done = false;
  {
    std::ifstream in(log);
    std::string line;
    while (!done && std::getline(in, line)) done = line == LiggghtsDeck::kDoneLine;
  }
  if (!done)
    throw LiggghtsRunError(job_dir + ": the run did not finish: " + log.string() + " has no line '" + LiggghtsDeck::kDoneLine +
                           "' (stopped at the time limit, or copied back while it ran?); " + log_line);
  auto rows = readLiggghtsForce(force.string());
  if (static_cast<int64_t>(rows.size()) != expected_rows)
    throw LiggghtsRunError(force.string() + ": " + std::to_string(rows.size()) + " rows, the deck writes " +
                           std::to_string(expected_rows) + " (copied back before the run had finished?); " + log_line);
  return rows;
}

std::vector<LiggghtsForceRow> readLiggghtsForce(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LiggghtsRunError(path + ": cannot open the LIGGGHTS force file");
  std::vector<LiggghtsForceRow> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    LiggghtsForceRow r;
    if (!(s >> r.step >> r.t_s >> r.x_ref_m >> r.force_n.x() >> r.force_n.y() >> r.force_n.z()))
      throw LiggghtsRunError(path + ":" + std::to_string(n) + ": expected 6 numbers (step t x_ref fx fy fz), got '" + line + "'");
    rows.push_back(r);
  }
  if (rows.empty()) throw LiggghtsRunError(path + ": the LIGGGHTS force file has no rows");
  return rows;
}

std::string liggghtsForceCsv(const std::vector<LiggghtsForceRow>& rows) {
  std::ostringstream o;
  o.precision(10);
  o << "t_s,x_ref_m,fx_n,fy_n,fz_n\n";
  for (const auto& r : rows) o << r.t_s << "," << r.x_ref_m << "," << r.force_n.x() << "," << r.force_n.y() << "," << r.force_n.z() << "\n";
  return o.str();
}

std::optional<double> liggghtsSettledSurface(const std::string& job_dir) {
  std::ifstream log(std::filesystem::path(job_dir) / LiggghtsDeck::kLogFile);
  const std::string tag = "soilbin surface_m ";
  std::string line;
  std::optional<double> surface_m;
  while (std::getline(log, line))
    if (line.rfind(tag, 0) == 0) surface_m = std::stod(line.substr(tag.size()));
  return surface_m;
}

}  // namespace soilbin_twin::twin
