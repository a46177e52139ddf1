// Minimal JSON text helpers for the outputs (no parsing).
#pragma once
#include <fmt/format.h>
#include <cmath>
#include <string>

namespace sphlub {

inline std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          o += fmt::format("\\u{:04x}", static_cast<int>(c));
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

// Numbers with full precision; non-finite values become null (JSON has no NaN).
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  return fmt::format("{:.17g}", x);
}

}  // namespace sphlub
