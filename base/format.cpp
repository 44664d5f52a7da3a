#include "base/format.h"

#include <cstdio>

namespace base {

std::string num(double x, int significant_digits) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.*g", significant_digits, x);
  if (n < int(sizeof buf)) return std::string(buf, std::size_t(n));
  // a precision beyond the buffer: format again into a string of the length printf asked for
  std::string s(std::size_t(n), '\0');
  std::snprintf(s.data(), s.size() + 1, "%.*g", significant_digits, x);
  return s;
}

}  // namespace base
