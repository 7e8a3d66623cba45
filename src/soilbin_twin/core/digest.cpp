// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/digest.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace soilbin_twin::core {

std::string hex16(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string fileDigest(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read (for its digest)");
  uint64_t h = 1469598103934665603ull;
  std::string chunk(1 << 16, '\0');
  while (f) {
    f.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    h = fnv1a64(chunk.substr(0, static_cast<std::size_t>(f.gcount())), h);
  }
  return hex16(h);
}

}  // namespace soilbin_twin::core
