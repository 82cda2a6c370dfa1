#pragma once
// The error for invalid input from outside (files, configs, flags, bytes). The message
// names what was wrong and where; nothing is changed when it is thrown.

#include <stdexcept>
#include <string>

namespace hobos {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hobos
