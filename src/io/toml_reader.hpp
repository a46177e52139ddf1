// Strict reader of one TOML table into a parameter struct (a visitor, see core/params.hpp).
// Every key must be known; values must have the right type and lie in the allowed range. Errors
// name the file, the full key and what is allowed.
#pragma once
#include <toml++/toml.h>
#include <set>
#include <string>

#include "core/error.hpp"
#include "core/params.hpp"

namespace sphlub {

class TomlReader final : public ParamReader {
 public:
  // `table` may be null (all defaults). `prefix` is prepended to keys in messages ("spheres.").
  TomlReader(const toml::table* table, std::string file, std::string prefix);

  void number(const char* key, double& x, const char* dim, const char* doc, Range r = {}) override;
  void integer(const char* key, long& x, const char* dim, const char* doc, Range r = {}) override;
  void boolean(const char* key, bool& x, const char* doc) override;
  void choice(const char* key, std::string& x, std::initializer_list<const char*> allowed,
              const char* doc) override;
  void text(const char* key, std::string& x, const char* doc) override;
  void vector3(const char* key, Vec3& x, const char* dim, const char* doc, Range r = {}) override;
  void bool3(const char* key, std::array<bool, 3>& x, const char* doc) override;
  // Marks a key as handled elsewhere (e.g. "type" of an effect entry).
  void skip(const char* key) { known_.insert(key); }
  bool has(const char* key) const { return table_ && table_->contains(key); }

  // Throws if the table has a key no visitor asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const override;
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

 private:
  const toml::node* get(const char* key);
  const toml::table* table_;
  std::string file_, prefix_;
  std::set<std::string> known_;
};

// Reads a whole struct and checks for unknown keys.
template <class P>
void read_params(const toml::table* table, const std::string& file, const std::string& prefix,
                 P& p) {
  TomlReader r(table, file, prefix);
  p.visit(r);
  r.finish();
}

std::string toml_type_name(const toml::node& n);

}  // namespace sphlub
