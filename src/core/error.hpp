// Errors for bad input: they always name the file (or "<embedded>", "--set"), the key and what is
// allowed, so that the CLI can print one clear line and exit non-zero.
#pragma once
#include <stdexcept>
#include <string>

namespace sphlub {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, const std::string& message)
      : std::runtime_error(format(file, key, message)),
        file_(std::move(file)),
        key_(std::move(key)),
        detail_(message) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  // The message without the file and key.
  const std::string& detail() const { return detail_; }

 private:
  static std::string format(const std::string& file, const std::string& key,
                            const std::string& message) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!key.empty()) s += ": key '" + key + "'";
    return s + ": " + message;
  }
  std::string file_, key_, detail_;
};

// A state the simulation cannot continue from (NaN, runaway); reported with context.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sphlub
