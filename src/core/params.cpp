#include "core/params.hpp"

#include <fmt/format.h>

namespace sphlub {

std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.10g}", x);
}

std::string Range::text() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  const std::string inf = inf_ok ? ", inf allowed" : ", finite";
  if (lo_inf && hi_inf) return inf_ok ? "any number" : "any finite number";
  if (hi_inf) return std::string(lo_open ? "> " : ">= ") + format_number(lo) + inf;
  if (lo_inf) return std::string(hi_open ? "< " : "<= ") + format_number(hi) + inf;
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

void DescribeVisitor::number(const char* key, double& x, const char* dim, const char* doc, Range) {
  info.push_back({prefix_ + key, format_number(x), "", dim, doc});
}
void DescribeVisitor::integer(const char* key, long& x, const char* dim, const char* doc, Range) {
  info.push_back({prefix_ + key, std::to_string(x), "", dim, doc});
}
void DescribeVisitor::boolean(const char* key, bool& x, const char* doc) {
  info.push_back({prefix_ + key, x ? "true" : "false", "", "-", doc});
}
void DescribeVisitor::choice(const char* key, std::string& x,
                             std::initializer_list<const char*> allowed, const char* doc) {
  std::string d = doc;
  d += " (one of:";
  for (const char* a : allowed) d += std::string(" ") + a;
  d += ")";
  info.push_back({prefix_ + key, "\"" + x + "\"", "", "-", d});
}
void DescribeVisitor::text(const char* key, std::string& x, const char* doc) {
  info.push_back({prefix_ + key, "\"" + x + "\"", "", "-", doc});
}
void DescribeVisitor::vector3(const char* key, Vec3& x, const char* dim, const char* doc, Range) {
  info.push_back(
      {prefix_ + key,
       "[" + format_number(x[0]) + ", " + format_number(x[1]) + ", " + format_number(x[2]) + "]",
       "", dim, doc});
}
void DescribeVisitor::bool3(const char* key, std::array<bool, 3>& x, const char* doc) {
  auto b = [](bool v) { return v ? "true" : "false"; };
  info.push_back({prefix_ + key, std::string("[") + b(x[0]) + ", " + b(x[1]) + ", " + b(x[2]) + "]",
                  "", "-", doc});
}

}  // namespace sphlub
