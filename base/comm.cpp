// The one-rank communicator.
#include "base/comm.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace base {

void SingleComm::allgather(std::span<const double> in, std::span<double> out) {
  if (out.size() != in.size()) throw std::invalid_argument("base::SingleComm::allgather: output of the wrong size");
  std::copy(in.begin(), in.end(), out.begin());
}

void SingleComm::abort(int code) { std::_Exit(code); }

}  // namespace base
