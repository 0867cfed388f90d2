// Plain 4x4 homogeneous matrices for tests that check transforms against arithmetic done here,
// not through the code under test.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace zeus::testing {

using Matrix4 = std::array<std::array<double, 4>, 4>;

inline Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 out{};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t k = 0; k < 4; ++k) out[i][j] += a[i][k] * b[k][j];
  return out;
}

// The largest element-wise difference: how far apart two transforms are, in one number.
inline double max_difference(const Matrix4& a, const Matrix4& b) {
  double d = 0;
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) d = std::max(d, std::abs(a[i][j] - b[i][j]));
  return d;
}

}  // namespace zeus::testing
