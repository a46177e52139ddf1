#include "io/toml_reader.hpp"

#include <fmt/format.h>

namespace sphlub {

std::string toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

TomlReader::TomlReader(const toml::table* table, std::string file, std::string prefix)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

void TomlReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, prefix_ + key, message);
}

const toml::node* TomlReader::get(const char* key) {
  known_.insert(key);
  if (!table_) return nullptr;
  return table_->get(key);
}

namespace {
bool as_double(const toml::node& n, double& out) {
  if (auto f = n.as_floating_point()) {
    out = f->get();
    return true;
  }
  if (auto i = n.as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  return false;
}
}  // namespace

void TomlReader::number(const char* key, double& x, const char* dim, const char* doc, Range r) {
  const toml::node* n = get(key);
  if (!n) return;
  double v = 0.0;
  if (!as_double(*n, v)) {
    fail(key,
         fmt::format("expected a number ({}; dimension {}), got {}", doc, dim, toml_type_name(*n)));
  }
  if (!r.contains(v)) {
    fail(key, fmt::format("value {} out of range: allowed {} (dimension {}; {})", format_number(v),
                          r.text(), dim, doc));
  }
  x = v;
}

void TomlReader::integer(const char* key, long& x, const char* dim, const char* doc, Range r) {
  const toml::node* n = get(key);
  if (!n) return;
  auto i = n->as_integer();
  if (!i) fail(key, fmt::format("expected an integer ({}), got {}", doc, toml_type_name(*n)));
  const long v = static_cast<long>(i->get());
  if (!r.contains(static_cast<double>(v))) {
    fail(key, fmt::format("value {} out of range: allowed {} (dimension {}; {})", v, r.text(), dim,
                          doc));
  }
  x = v;
}

void TomlReader::boolean(const char* key, bool& x, const char* doc) {
  const toml::node* n = get(key);
  if (!n) return;
  auto b = n->as_boolean();
  if (!b) fail(key, fmt::format("expected true or false ({}), got {}", doc, toml_type_name(*n)));
  x = b->get();
}

void TomlReader::choice(const char* key, std::string& x, std::initializer_list<const char*> allowed,
                        const char* doc) {
  const toml::node* n = get(key);
  if (!n) return;
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
  auto s = n->as_string();
  if (!s)
    fail(key,
         fmt::format("expected a string, one of {} ({}), got {}", list, doc, toml_type_name(*n)));
  for (const char* a : allowed) {
    if (s->get() == a) {
      x = s->get();
      return;
    }
  }
  fail(key, fmt::format("unknown value \"{}\": allowed {}", s->get(), list));
}

void TomlReader::text(const char* key, std::string& x, const char* doc) {
  const toml::node* n = get(key);
  if (!n) return;
  auto s = n->as_string();
  if (!s) fail(key, fmt::format("expected a string ({}), got {}", doc, toml_type_name(*n)));
  x = s->get();
}

void TomlReader::vector3(const char* key, Vec3& x, const char* dim, const char* doc, Range r) {
  const toml::node* n = get(key);
  if (!n) return;
  auto a = n->as_array();
  if (!a || a->size() != 3) {
    fail(key, fmt::format("expected an array of 3 numbers ({}; dimension {})", doc, dim));
  }
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!as_double(*a->get(k), v[k])) {
      fail(key, fmt::format("element {} is {}, expected a number", k, toml_type_name(*a->get(k))));
    }
    if (!std::isfinite(v[k]) || !r.contains(v[k])) {
      fail(key, fmt::format("element {} = {} out of range: allowed {} (dimension {})", k,
                            format_number(v[k]), r.text(), dim));
    }
  }
  x = v;
}

void TomlReader::bool3(const char* key, std::array<bool, 3>& x, const char* doc) {
  const toml::node* n = get(key);
  if (!n) return;
  auto a = n->as_array();
  if (!a || a->size() != 3) fail(key, fmt::format("expected an array of 3 booleans ({})", doc));
  for (int k = 0; k < 3; ++k) {
    auto b = a->get(k)->as_boolean();
    if (!b)
      fail(key,
           fmt::format("element {} is {}, expected true or false", k, toml_type_name(*a->get(k))));
    x[k] = b->get();
  }
}

void TomlReader::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    std::string allowed;
    for (const std::string& a : known_) allowed += (allowed.empty() ? "" : ", ") + a;
    fail(key, fmt::format("unknown key; allowed here: {}", allowed));
  }
}

}  // namespace sphlub
