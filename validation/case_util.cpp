#include "validation/case_util.hpp"

#include <cmath>

#include "validation/cases.hpp"

namespace sphlub {

Scene inline_scene(const std::string& case_name, const std::string& toml) {
  return parse_scene(toml, "<validation:" + case_name + ">", "");
}

CaseResult check_abs(const std::string& name, const std::string& metric, double value,
                     double reference, double tolerance, const std::string& detail) {
  CaseResult r{name, metric, value, reference, tolerance, false, 0.0, detail};
  r.passed = std::abs(value - reference) <= tolerance;
  return r;
}

CaseResult check_rel(const std::string& name, const std::string& metric, double value,
                     double reference, double tolerance, const std::string& detail) {
  CaseResult r{name, metric, value, reference, tolerance, false, 0.0, detail};
  r.passed = std::abs(value - reference) <= tolerance * std::abs(reference);
  return r;
}

CaseResult check_true(const std::string& name, const std::string& metric, bool ok,
                      const std::string& detail) {
  return CaseResult{name, metric, ok ? 1.0 : 0.0, 1.0, 0.0, ok, 0.0, detail};
}

CaseResult report(const std::string& name, const std::string& metric, double value,
                  double reference, const std::string& detail) {
  return CaseResult{name,         metric, value, reference,
                    std::nan(""), true,   0.0,   "report only: " + detail};
}

}  // namespace sphlub

namespace sphlub {

CaseResult costed(CaseResult c, double seconds, long particles, long steps) {
  c.wall_seconds = seconds;
  c.particles = particles;
  c.steps = steps;
  return c;
}

double krieger_dougherty(double phi) {
  return std::pow(1.0 - phi / 0.63, -2.5 * 0.63);
}

double zarraga_fit(double phi) {
  return std::exp(-2.34 * phi) * std::pow(1.0 - phi / 0.62, -3.0);
}

}  // namespace sphlub
