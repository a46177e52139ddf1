// Parameters are plain structs whose member initialisers are the defaults (the one place they
// live). Each struct has `template <class V> void visit(V& v)` that names every parameter with
// its dimension, allowed range and one-line doc; the scene reader, `describe` and the outputs are
// visitors. Dimensions are in reduced units: a (sphere radius), eta0 (solvent viscosity),
// F0 (repulsion force scale); "1" means dimensionless.
#pragma once
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <array>

#include "core/types.hpp"

namespace sphlub {

// One resolved parameter, as printed by `sphlub describe` and stored in every output.
struct ParamInfo {
  std::string key;        // scene key, e.g. "h_min"
  std::string value;      // resolved value as text
  std::string fallback;   // default value as text
  std::string dimension;  // in reduced units: "a", "eta0", "1", "F0", ...
  std::string doc;        // one line
};

// Allowed interval of a number; open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  // Infinity is a value of this key (e.g. "no cap", "never thins"); otherwise every number must
  // be finite, whatever the interval.
  bool inf_ok = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range positive_or_inf() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false, true};
  }
  static Range at_least_or_inf(double a) {
    return {a, std::numeric_limits<double>::infinity(), false, false, true};
  }
  static Range non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  bool contains(double x) const {
    if (std::isnan(x)) return false;
    if (std::isinf(x) && !inf_ok) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  std::string text() const;
};

std::string format_number(double x);

// A reader of one table of parameters into a parameter struct's visit(): what the effect
// registry (effects/registry.hpp) builds an effect from without knowing the file format. The
// scene's strict TOML reader (io/toml_reader.hpp) is one.
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  virtual void number(const char* key, double& x, const char* dim, const char* doc,
                      Range r = {}) = 0;
  virtual void integer(const char* key, long& x, const char* dim, const char* doc,
                       Range r = {}) = 0;
  virtual void boolean(const char* key, bool& x, const char* doc) = 0;
  virtual void choice(const char* key, std::string& x, std::initializer_list<const char*> allowed,
                      const char* doc) = 0;
  virtual void text(const char* key, std::string& x, const char* doc) = 0;
  virtual void vector3(const char* key, Vec3& x, const char* dim, const char* doc,
                       Range r = {}) = 0;
  virtual void bool3(const char* key, std::array<bool, 3>& x, const char* doc) = 0;
  // Throws InputError naming the table's file and the full key.
  [[noreturn]] virtual void fail(const std::string& key, const std::string& message) const = 0;
};

// Collects ParamInfo for `describe` and outputs. `defaults` is a default-constructed struct of
// the same type, visited in lock-step, so the default column comes from the initialisers.
class DescribeVisitor {
 public:
  explicit DescribeVisitor(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void number(const char* key, double& x, const char* dim, const char* doc, Range = {});
  void integer(const char* key, long& x, const char* dim, const char* doc, Range = {});
  void boolean(const char* key, bool& x, const char* doc);
  void choice(const char* key, std::string& x, std::initializer_list<const char*> allowed,
              const char* doc);
  void text(const char* key, std::string& x, const char* doc);
  void vector3(const char* key, Vec3& x, const char* dim, const char* doc, Range = {});
  void bool3(const char* key, std::array<bool, 3>& x, const char* doc);

  std::vector<ParamInfo> info;

 private:
  std::string prefix_;
};

// Describes a parameter struct: values from `p`, defaults from a default-constructed P.
template <class P>
std::vector<ParamInfo> describe_params(const P& p, const std::string& prefix = "") {
  DescribeVisitor values(prefix), defaults(prefix);
  P copy = p;
  P fresh{};
  copy.visit(values);
  fresh.visit(defaults);
  for (std::size_t k = 0; k < values.info.size() && k < defaults.info.size(); ++k) {
    values.info[k].fallback = defaults.info[k].value;
  }
  return values.info;
}

}  // namespace sphlub
