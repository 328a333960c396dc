#pragma once
// Dense kernels for the integrator's small linear systems (9 x 9 on the paper's biped), on
// column-major storage: Cholesky, its solve and a matrix-vector product. Each is a template on
// the size: N > 0 fixes n at compile time, so that the loops unroll and vectorise, N = 0 reads it
// from the argument. At these sizes Eigen's dynamic-size routines spend more on their set-up than
// on the ~n³/6 multiply-adds. The operations and their order are the same for every N, so any N
// gives the same bits.
#include <cmath>

// Every loop unrolled whole when N fixes its bounds: a triangular loop's varying trip counts
// otherwise end in a mispredicted branch each (the solves' critical path is short enough for
// that to be most of their time).
#define BIPEDSIM_UNROLL _Pragma("GCC unroll 16")

namespace bipedsim::small_dense {

template <int N>
constexpr int size_of(int n) {
  return N > 0 ? N : n;
}

/// A = L Lᵀ in place: the lower triangle of the n x n matrix m becomes L (the upper is neither
/// read nor changed); false when A is not positive definite.
template <int N>
bool cholesky_in_place(double* m, int n_runtime) {
  const int n = size_of<N>(n_runtime);  // L(i, k) is m[k n + i]
  BIPEDSIM_UNROLL
  for (int j = 0; j < n; ++j) {
    double d = m[j * n + j];
    BIPEDSIM_UNROLL
    for (int k = 0; k < j; ++k) d -= m[k * n + j] * m[k * n + j];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    m[j * n + j] = d;
    BIPEDSIM_UNROLL
    for (int i = j + 1; i < n; ++i) {
      double sum = m[j * n + i];
      BIPEDSIM_UNROLL
      for (int k = 0; k < j; ++k) sum -= m[k * n + i] * m[k * n + j];
      m[j * n + i] = sum / d;
    }
  }
  return true;
}

/// Solves L Lᵀ x = b in place (x holds b on entry), L from cholesky_in_place.
template <int N>
void cholesky_solve(const double* l, double* x, int n_runtime) {
  const int n = size_of<N>(n_runtime);
  BIPEDSIM_UNROLL
  for (int i = 0; i < n; ++i) {  // L y = b
    double sum = x[i];
    BIPEDSIM_UNROLL
    for (int k = 0; k < i; ++k) sum -= l[k * n + i] * x[k];
    x[i] = sum / l[i * n + i];
  }
  BIPEDSIM_UNROLL
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double sum = x[i];
    BIPEDSIM_UNROLL
    for (int k = i + 1; k < n; ++k) sum -= l[i * n + k] * x[k];
    x[i] = sum / l[i * n + i];
  }
}

/// y = A x for the n x (columns_per_row n) matrix a, by columns.
template <int N>
void multiply(const double* a, int columns_per_row, const double* x, double* y, int n_runtime) {
  const int n = size_of<N>(n_runtime);
  BIPEDSIM_UNROLL
  for (int r = 0; r < n; ++r) y[r] = 0.0;
  BIPEDSIM_UNROLL
  for (int c = 0; c < columns_per_row * n; ++c) {
    const double xc = x[c];
    BIPEDSIM_UNROLL
    for (int r = 0; r < n; ++r) y[r] += a[c * n + r] * xc;
  }
}

/// The kernels for one size, compiled for it when it is a common one (3 to 12).
struct Kernels {
  bool (*cholesky_in_place)(double*, int);
  void (*cholesky_solve)(const double*, double*, int);
  void (*multiply)(const double*, int, const double*, double*, int);
};

template <int N>
constexpr Kernels kernels_of() {
  return {&small_dense::cholesky_in_place<N>, &small_dense::cholesky_solve<N>,
          &small_dense::multiply<N>};
}

inline Kernels kernels_for(int n) {
  switch (n) {
    case 3: return kernels_of<3>();
    case 4: return kernels_of<4>();
    case 5: return kernels_of<5>();
    case 6: return kernels_of<6>();
    case 7: return kernels_of<7>();
    case 8: return kernels_of<8>();
    case 9: return kernels_of<9>();
    case 10: return kernels_of<10>();
    case 11: return kernels_of<11>();
    case 12: return kernels_of<12>();
    default: return kernels_of<0>();
  }
}

}  // namespace bipedsim::small_dense

#undef BIPEDSIM_UNROLL
