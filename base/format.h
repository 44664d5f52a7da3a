// Numbers as text: printf's %g form at a chosen number of significant digits.
#pragma once
#include <string>

namespace base {

// significant digits with which a double / a float reads back bit for bit
inline constexpr int kDoubleDigits = 17;
inline constexpr int kFloatDigits = 9;

// x as printf's "%.<significant_digits>g"; the default 6 is plain "%g", for messages
std::string num(double x, int significant_digits = 6);

// x with the digits of a double, for text that must read back as the same double
inline std::string num_double(double x) { return num(x, kDoubleDigits); }

// x with the digits of a float, for values computed or stored in float precision
inline std::string num_float(double x) { return num(x, kFloatDigits); }

}  // namespace base
