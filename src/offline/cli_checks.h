// SPDX-License-Identifier: MIT
#pragma once
// Validators the command-line programs share (CLI11): CLI::Range and CLI::PositiveNumber let
// "nan" through (every comparison with NaN is false), and "inf" meets an open upper end.
#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace soilbin_twin::cli {

inline std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// A finite number (refuses "nan", "inf", and text that is not a number).
inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number";
        if (!std::isfinite(v)) return "'" + input + "' is not a finite number";
        return "";
      },
      "FINITE");
}

/// A finite number in [lo, hi], with its unit in the message.
inline CLI::Validator finiteIn(double lo, double hi, const std::string& unit) {
  return CLI::Validator(
      [lo, hi, unit](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number";
        if (!std::isfinite(v)) return "'" + input + "' is not a finite number";
        if (v < lo || v > hi)
          return "'" + input + "' is outside [" + number(lo) + ", " + number(hi) + "] " + unit;
        return "";
      },
      "in [" + number(lo) + ", " + number(hi) + "] " + unit);
}

}  // namespace soilbin_twin::cli
