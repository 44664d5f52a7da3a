// herd dynamics' input: one JSON line {"q":[nq], "v":[nv], "tau":[nv]} read and checked.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace tools {

struct DynamicsInput {
  std::vector<double> q, v, tau;
};

// line `line` of stdin: nullopt when blank (spaces, tabs, CR), else exactly the fields q, v, tau of
// nq, nv, nv finite numbers, the base quaternion q[3:7] of unit norm within 1e-6 (then normalized).
// Throws std::runtime_error "stdin line <line>: <what>" naming the field.
std::optional<DynamicsInput> parse_dynamics_line(const std::string& text, int nq, int nv, long line);

// throws "stdin line <line>: ..." when a value of the output `field` (qacc, M) is not finite
void check_dynamics_output(const std::vector<double>& x, const char* field, long line);

}  // namespace tools
