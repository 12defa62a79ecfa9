// User-facing errors: bad files, bad options. The message is one line that
// names the file (or option) and the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace mesoscan {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// Throws InputError("<where>: <what>") when `ok` is false.
inline void Require(bool ok, const std::string& where,
                    const std::string& what) {
  if (!ok) throw InputError(where + ": " + what);
}

}  // namespace mesoscan
