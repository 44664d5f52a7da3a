// libFuzzer harness of the training config (rl/runner/config.h): the input is YAML text, then after
// a line "%%" one dotted override per line. A config that loads and validates must print as YAML
// that loads back to the same YAML.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/runner/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t cut = in.find("\n%%\n");
  const std::string yaml = in.substr(0, cut);
  std::vector<std::string> overrides;
  if (cut != std::string::npos)
    for (size_t b = cut + 4; b <= in.size();) {
      size_t e = in.find('\n', b);
      if (e == std::string::npos) e = in.size();
      overrides.push_back(in.substr(b, e - b));
      b = e + 1;
    }
  rl::TrainConfig c;
  try {
    c = rl::parse_train_config(yaml, "fuzz.yaml", overrides);
    rl::validate(c);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string text = rl::to_yaml(c);
  if (rl::to_yaml(rl::parse_train_config(text, "fuzz.yaml written back")) != text) std::abort();
  return 0;
}
