// A fixed right operand of the truncated product, prepared once (an untextured reflectance, an
// untextured emitter): product(a, b) becomes Σ_j a_j m_j, with the columns
//   m_0[k] = b_k,   m_j[k] = b_{|k−j|} + b_{k+j}  (j ≥ 1; the second term while k + j < n)
// of the product formula p_k = a₀ b_k + Σ_{j≥1} a_j (b_{|k−j|} + b_{k+j}) (docs/math.md (3.1), (3.3)) stored as
// aligned vectors. Each column then costs one multiply-add per vector of lanes, where the product
// kernel gathers and adds two slices of b. The kernel (KernelTable::productColumns) follows the
// level's product kernel step for step, so multiply() gives the bits of productInto(a, operand())
// (up to the sign of a zero result); tests/fourier/test_product_operand.cpp checks it at every
// level and every M+1.
//
// Memory: (paddedSize(n) + 4) columns of roundUp(n, 16) floats (3.5 KB at M+1 = 21, 17 KB at 64),
// shared by copies (immutable once built).
#pragma once
#include <memory>

#include "coeffs.h"

namespace hf::fourier {

class ProductOperand {
 public:
  ProductOperand() = default;
  explicit ProductOperand(const Coeffs& b);
  bool empty() const { return n_ == 0; }
  int size() const { return n_; }
  const Coeffs& operand() const { return b_; }
  size_t memoryBytes() const { return size_t(cols_) * stride_ * sizeof(float); }
  // The columns as KernelTable::productColumns reads them (tests call each level's kernel).
  const float* columns() const { return m_.get(); }
  int stride() const { return stride_; }
  // out = P_M(a·operand()) (out may be a). An a of another size takes the general product.
  void multiply(const Coeffs& a, Coeffs& out) const {
    if (a.n != n_) {
      productInto(a, b_, out);
      return;
    }
    kernels().productColumns[paddedSize(n_) >> 2](a.c, m_.get(), stride_, n_, out.c);
    out.n = n_;
    out.zeroTail();
  }

 private:
  int n_ = 0, stride_ = 0, cols_ = 0;
  Coeffs b_;
  std::shared_ptr<const float> m_;  // cols_ columns of stride_ floats, 64-byte aligned
};

}  // namespace hf::fourier
