// The truncated product with a PREPARED right operand (kernel_table.h: productColumns;
// product_operand.h), written ONCE, generic over a level's vector type. Textually included by
// kernels_sse2.cpp, kernels_avx2.cpp and kernels_avx512.cpp INSIDE their anonymous namespace, after
// MlpVec (the level's vector traits, sine_mlp_kernel.inc) and after the level has defined
//   constexpr int productAccumulators(int N)   the R of its product kernel for padded size N
//   constexpr bool productTreeSum(int N)        whether that kernel sums its R accumulators as a
//                                               tree (a0 + a1) + (a2 + a3) instead of in order.
// It includes nothing and must not be included anywhere else.
//
// With the columns m_j[k] = b_k (j = 0), b_{|k−j|} + b_{k+j} (j ≥ 1; the second term only while
// k + j < n) of a fixed operand b, p_k = Σ_j a_j m_j[k]: per column and lane ONE multiply-add of
// a loaded column, where the product kernel gathers two slices of b (permutes, masked loads) and
// adds them. Column j goes to accumulator j mod R, each step a_j·m + acc as that level's product
// kernel does (FMA at AVX2/AVX-512, a rounded multiply then an add at SSE2), and the accumulators
// are summed in the kernel's order: lane by lane the same operations in the same order, hence the
// same bits (up to the sign of a zero result), which tests/fourier checks at every level.
// Reads a[0 .. roundUp(n, R)) (the padding invariant makes the entries from n on zero), columns
// 0 .. roundUp(n, R) of m (stride floats apart, 64-byte aligned; rows ≥ n zero), writes
// p[0 .. NV·L) (NV = the vectors of N lanes), lanes from n on zero.
#ifndef HF_SINE_MLP_KERNEL_LEVEL
#error "product_columns_kernel.inc belongs inside a kernels_<level>.cpp (kernel_table.h)"
#endif

template <int N, int R, bool Tree, int... Vs>
HF_INLINE void productColumnsBody(const float* a, const float* m, int stride, int n, float* p,
                                  std::integer_sequence<int, Vs...>) {
  using V = MlpVec;
  using VR = MlpVec::R;
  constexpr int NV = sizeof...(Vs);
  VR acc[R][NV];
  for (int r = 0; r < R; ++r) ((acc[r][Vs] = V::set1(0.0f)), ...);
  const int cols = (n + R - 1) / R * R;
  for (int j = 0; j < cols; j += R) {
    const float* col = m + j * stride;
#pragma GCC unroll 4
    for (int r = 0; r < R; ++r) {
      const VR aj = V::bcast(a + j + r);
      const float* c = col + r * stride;
      ((acc[r][Vs] = V::fma(aj, V::load(c + Vs * kL), acc[r][Vs])), ...);
    }
  }
  auto one = [&](auto vc) {
    constexpr int v = decltype(vc)::value;
    VR s;
    if constexpr (Tree) {
      static_assert(R == 4, "tree sum of four accumulators");
      s = V::add(V::add(acc[0][v], acc[1][v]), V::add(acc[2][v], acc[3][v]));
    } else {
      s = acc[0][v];
      for (int r = 1; r < R; ++r) s = V::add(s, acc[r][v]);
    }
    V::storeu(p + v * kL, s);
  };
  (one(std::integral_constant<int, Vs>{}), ...);
}
template <int N>
void productColumnsK(const float* a, const float* m, int stride, int n, float* p) {
  constexpr int R = productAccumulators(N);
  productColumnsBody<N, R, productTreeSum(N)>(a, m, stride, n, p,
                                              std::make_integer_sequence<int, (N + kL - 1) / kL>{});
}
template <int... Q>
void fillProductColumns(KernelTable& t, std::integer_sequence<int, Q...>) {
  t.productColumns[0] = nullptr;
  ((t.productColumns[Q + 1] = &productColumnsK<4 * (Q + 1)>), ...);
}
