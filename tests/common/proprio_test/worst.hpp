// The worse of two errors for a test's worst-of loop, a NaN counting as the worst of all.
// std::max(worst, NaN) and std::fmax(worst, NaN) both keep `worst`, so a solver whose output
// went NaN would otherwise leave the bound untouched and pass.
#pragma once

#include <cmath>
#include <limits>

namespace proprio::test {

template <class T>
[[nodiscard]] T WorseOf(T worst, T error) {
  if (std::isnan(error) || std::isnan(worst)) return std::numeric_limits<T>::infinity();
  return error > worst ? error : worst;
}

}  // namespace proprio::test
