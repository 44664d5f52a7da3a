// Number formatting shared by the curriculum's error messages and reports.
#pragma once
#include <cstdio>
#include <string>

namespace curriculum {

// x in printf's %g form (shortest readable), for messages that name a value
inline std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace curriculum
