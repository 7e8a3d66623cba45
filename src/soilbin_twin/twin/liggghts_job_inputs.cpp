// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/liggghts_job_inputs.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "soilbin_twin/core/digest.h"

namespace soilbin_twin::twin {
namespace {

constexpr const char* kFormat = "soilbin_liggghts_job_inputs";

/// Digest of what a LIGGGHTS job takes from the measured pass: the cart motion and the events
/// (pass bounds, depth), to the last bit.
std::string passDigest(const core::PassRecord& pass) {
  uint64_t h = core::fnv1a64("");
  char b[160];
  for (const auto& c : pass.cart) {
    std::snprintf(b, sizeof b, "cart %.17g %.17g\n", c.time_s, c.position_m);
    h = core::fnv1a64(b, h);
  }
  for (const auto& e : pass.events) {
    std::snprintf(b, sizeof b, "event %d %d %.17g %.17g %.17g %.17g ", e.type, e.pass_id, e.time_s, e.speed_mps, e.distance_m, e.depth_m);
    h = core::fnv1a64(b + e.tool + " " + e.reason + "\n", h);
  }
  return core::hex16(h);
}

const LiggghtsJobInputs::Part* find(const LiggghtsJobInputs& in, const std::string& what) {
  for (const auto& p : in.parts)
    if (p.what == what) return &p;
  return nullptr;
}

}  // namespace

LiggghtsJobInputs LiggghtsJobInputs::of(const TwinConfig& config, const core::PassRecord& measured) {
  LiggghtsJobInputs in;
  int mesh = 0;
  for (const auto& [what, file] : config.inputFiles())
    in.parts.push_back({what == "mesh" ? "mesh " + std::to_string(++mesh) : what, file, core::fileDigest(file)});
  in.parts.push_back({"measured pass", measured.source, passDigest(measured)});
  return in;
}

std::vector<std::string> LiggghtsJobInputs::differencesFrom(const LiggghtsJobInputs& written) const {
  std::vector<std::string> out;
  for (const auto& p : parts) {
    const Part* w = find(written, p.what);
    if (!w) out.push_back(p.what + ": " + p.file + " is given, the folder was written without one");
    else if (w->digest != p.digest)
      out.push_back(p.what + ": written for " + w->file + " (digest " + w->digest + "), given " + p.file + " (digest " + p.digest + ")");
  }
  for (const auto& w : written.parts)
    if (!find(*this, w.what)) out.push_back(w.what + ": written for " + w.file + ", none is given now");
  return out;
}

void LiggghtsJobInputs::save(const std::string& path) const {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormat << YAML::Key << "version" << YAML::Value << 1
    << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : parts)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "what" << YAML::Value << p.what << YAML::Key << "file" << YAML::Value << p.file
      << YAML::Key << "digest" << YAML::Value << p.digest << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(path);
  f << "# The inputs this LIGGGHTS job folder was written from (soilbin twin --engine liggghts);\n"
    << "# --collect brings its results back only for the same ones.\n"
    << e.c_str() << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write the job's inputs");
}

LiggghtsJobInputs LiggghtsJobInputs::load(const std::string& path) {
  LiggghtsJobInputs in;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (root["format"].as<std::string>("") != kFormat || root["version"].as<int>(0) != 1)
      throw std::runtime_error(std::string("not a ") + kFormat + " version 1 file");
    for (const auto& p : root["inputs"])
      in.parts.push_back({p["what"].as<std::string>(), p["file"].as<std::string>(), p["digest"].as<std::string>()});
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": missing (not a job folder written by soilbin twin --engine liggghts?)");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return in;
}

}  // namespace soilbin_twin::twin
