#pragma once
// Dense kernels for the integrator's small linear systems (9 x 9 on the paper's biped), on
// column-major storage: Cholesky, its solve and a matrix-vector product. Each is a template on
// the size: N > 0 fixes n at compile time, so that the loops unroll and vectorise, N = 0 reads it
// from the argument. At these sizes Eigen's dynamic-size routines spend more on their set-up than
// on the ~n³/6 multiply-adds, and a solve is bound by its chain of dependent operations, which
// the layout below keeps short. The operations and their order are the same for every N, so any
// N gives the same bits.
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

/// A = L Lᵀ in place, for the solve below: the n x n matrix m's strict lower triangle becomes L's,
/// its diagonal 1 / L(j, j), its strict upper triangle Lᵀ's (m(i, j) = L(j, i) for i < j), so
/// that both triangular solves run down contiguous columns and multiply instead of divide. Reads
/// only A's lower triangle; false when A is not positive definite (m is then neither).
template <int N>
bool cholesky_in_place(double* m, int n_runtime) {
  const int n = size_of<N>(n_runtime);  // L(i, k) is m[k n + i]; for k < i, also m[i n + k]
  BIPEDSIM_UNROLL
  for (int j = 0; j < n; ++j) {
    const double* row_j = m + j * n;  // L(j, k) for k < j, from the upper copy
    double d = m[j * n + j];
    BIPEDSIM_UNROLL
    for (int k = 0; k < j; ++k) d -= row_j[k] * row_j[k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    BIPEDSIM_UNROLL
    for (int i = j + 1; i < n; ++i) {
      const double* row_i = m + i * n;  // L(i, k) for k < j
      double sum = m[j * n + i];
      BIPEDSIM_UNROLL
      for (int k = 0; k < j; ++k) sum -= row_i[k] * row_j[k];
      m[j * n + i] = sum / d;
      m[i * n + j] = sum / d;
    }
    m[j * n + j] = 1.0 / d;
  }
  return true;
}

/// Solves L Lᵀ x = b in place (x holds b on entry), m from cholesky_in_place. Both passes by
/// columns: each x(k), once known, is taken out of the rows still to come.
template <int N>
void cholesky_solve(const double* m, double* x, int n_runtime) {
  const int n = size_of<N>(n_runtime);
  BIPEDSIM_UNROLL
  for (int k = 0; k < n; ++k) {  // L y = b
    const double* column = m + k * n;
    const double xk = x[k] * column[k];
    x[k] = xk;
    BIPEDSIM_UNROLL
    for (int i = k + 1; i < n; ++i) x[i] -= column[i] * xk;
  }
  BIPEDSIM_UNROLL
  for (int k = n - 1; k >= 0; --k) {  // Lᵀ x = y
    const double* column = m + k * n;  // Lᵀ(i, k) = L(k, i) for i < k
    const double xk = x[k] * column[k];
    x[k] = xk;
    BIPEDSIM_UNROLL
    for (int i = 0; i < k; ++i) x[i] -= column[i] * xk;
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
