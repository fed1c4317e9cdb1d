#include "product_operand.h"

#include <cstdlib>
#include <new>

namespace hf::fourier {

ProductOperand::ProductOperand(const Coeffs& b) : n_(b.n), b_(b) {
  const int n = b.n;
  stride_ = (paddedSize(n) + 15) & ~15;
  cols_ = paddedSize(n) + 4;  // the kernels read columns up to roundUp(n, R) ≤ n + 3
  const size_t bytes = size_t(cols_) * stride_ * sizeof(float);
  float* m = static_cast<float*>(std::aligned_alloc(64, bytes));
  if (!m) throw std::bad_alloc();
  m_ = std::shared_ptr<const float>(m, [](const float* q) { std::free(const_cast<float*>(q)); });
  for (int i = 0; i < cols_ * stride_; ++i) m[i] = 0.0f;
  for (int k = 0; k < n; ++k) m[k] = b.c[k];
  for (int j = 1; j < n; ++j)
    for (int k = 0; k < n; ++k) {
      const float lo = b.c[k >= j ? k - j : j - k];
      m[size_t(j) * stride_ + k] = k + j < n ? lo + b.c[k + j] : lo;
    }
}

}  // namespace hf::fourier
