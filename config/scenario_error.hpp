#pragma once
/// The error of every file the loaders refuse: scenarios, families and traces' embedded
/// scenarios, whether their shape (config/toml_shape.hpp) or their content is wrong.

#include <stdexcept>
#include <string>

namespace sortcheck::config {

/// A scenario file that cannot be used. `what()` is "FILE:LINE: message".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, long line, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + message) {}
};

}  // namespace sortcheck::config
