#pragma once
// The few Fortran BLAS-3 / LAPACK entry points the identification hot path calls directly
// (OpenBLAS dispatches them to the host's vector units; Eigen's own kernels are built for the
// baseline ISA). Column-major, Fortran calling convention.

#include <Eigen/Dense>

extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const double* alpha, const double* a, const int* lda, double* b,
            const int* ldb);
void dpstrf_(const char* uplo, const int* n, double* a, const int* lda, int* piv, int* rank,
             const double* tol, double* work, int* info);
void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
             double* work, const int* lwork, int* iwork, const int* liwork, int* info);
}

namespace midaas::ssid::detail {

// C += alpha * op(A) * op(B) on column-major blocks described by pointer + leading dimension.
inline void gemm(char ta, char tb, int m, int n, int k, double alpha, const double* a, int lda,
                 const double* b, int ldb, double beta, double* c, int ldc) {
  if (m == 0 || n == 0)
    return;
  dgemm_(&ta, &tb, &m, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc);
}

// Lower triangle of C += alpha * A^T A (A is k x n) when trans == 'T', or A A^T when 'N'.
inline void syrk_lower(char trans, int n, int k, double alpha, const double* a, int lda,
                       double beta, double* c, int ldc) {
  if (n == 0)
    return;
  const char uplo = 'L';
  dsyrk_(&uplo, &trans, &n, &k, &alpha, a, &lda, &beta, c, &ldc);
}

// Fills the upper triangle from the lower one.
inline void symmetrize_from_lower(Eigen::MatrixXd& c) {
  c.triangularView<Eigen::StrictlyUpper>() = c.transpose().triangularView<Eigen::StrictlyUpper>();
}

}  // namespace midaas::ssid::detail
