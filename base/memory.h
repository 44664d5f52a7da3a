// What this process may still allocate: the kernel's estimate of available memory, capped by the
// address-space limit (ulimit -v), so a size from a config or flag can be refused before it is used.
#pragma once
#include <optional>

namespace base {

// min(MemAvailable of /proc/meminfo, RLIMIT_AS) in bytes; nullopt when neither can be read
std::optional<double> available_memory();

}  // namespace base
