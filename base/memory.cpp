#include "base/memory.h"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace base {

std::optional<double> available_memory() {
  std::optional<double> avail;
  std::ifstream in("/proc/meminfo");
  for (std::string key; in >> key;) {
    double kb = 0;
    in >> kb;
    if (key == "MemAvailable:") {
      avail = kb * 1024.0;
      break;
    }
    in.ignore(1 << 10, '\n');
  }
  rlimit lim{};
  if (getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
    avail = std::min(avail.value_or(double(lim.rlim_cur)), double(lim.rlim_cur));
  return avail;
}

}  // namespace base
