// A CSV line split at the commas outside double quotes (the quotes dropped), for tests that read
// Herd's CSV files.
#pragma once
#include <string>
#include <vector>

namespace test_support {

inline std::vector<std::string> split_csv(const std::string& s) {
  std::vector<std::string> v;
  std::string cur;
  bool quoted = false;
  for (char c : s) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) v.push_back(cur), cur.clear();
    else cur += c;
  }
  v.push_back(cur);
  return v;
}

}  // namespace test_support
