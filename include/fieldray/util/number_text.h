// A number as messages and metadata write it: 9 significant digits, so 1e-300 reads 1e-300
// (std::to_string's fixed six decimals made it 0.000000) and 0.1 reads 0.1.
#pragma once

#include <sstream>
#include <string>

namespace fieldray {

inline std::string numberText(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace fieldray
