// Whole numbers written as text (sizes, counts, schedules): digits only, no
// sign, no exponent, so nothing larger than an int can be cast.
#pragma once

#include <cstdlib>
#include <string>

namespace mesoscan {

// The value of `s` if it is 1 to 9 decimal digits and at most `max`, else -1.
inline int ParseCount(const std::string& s, int max) {
  if (s.empty() || s.size() > 9) return -1;
  for (char c : s)
    if (c < '0' || c > '9') return -1;
  const int v = std::atoi(s.c_str());
  return v <= max ? v : -1;
}

}  // namespace mesoscan
