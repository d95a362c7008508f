#include "adapt/synthesis/pair_scaling.hpp"

namespace midaas::synthesis {
namespace {

// One block of D_w: rows/columns a (and a + 1 for a pair), c = Re w_a, s = Im w_a.
struct Block {
  Eigen::Index a;
  bool pair;
  double c, s;
};

std::vector<Block> blocks(const std::vector<Eigen::Index>& partner, const Eigen::VectorXcd& w) {
  std::vector<Block> out;
  const Eigen::Index n = static_cast<Eigen::Index>(partner.size());
  out.reserve(static_cast<size_t>(n));
  for (Eigen::Index a = 0; a < n; ++a) {
    const bool pair = partner[static_cast<size_t>(a)] != a;
    out.push_back({a, pair, w(a).real(), w(a).imag()});
    if (pair)
      ++a;
  }
  return out;
}

}  // namespace

void scale_rows_by_pair_diagonal(const std::vector<Eigen::Index>& partner,
                                 const Eigen::VectorXcd& w, Eigen::MatrixXd& R) {
  const std::vector<Block> bs = blocks(partner, w);
  // Column by column (contiguous in column-major storage).
  for (Eigen::Index j = 0; j < R.cols(); ++j) {
    double* col = R.col(j).data();
    for (const Block& b : bs) {
      if (!b.pair) {
        col[b.a] *= b.c;
        continue;
      }
      const double x = col[b.a], y = col[b.a + 1];
      col[b.a] = b.c * x - b.s * y;
      col[b.a + 1] = b.s * x + b.c * y;
    }
  }
}

void scale_cols_by_pair_diagonal(const std::vector<Eigen::Index>& partner,
                                 const Eigen::VectorXcd& w, Eigen::MatrixXd& R) {
  const Eigen::Index m = R.rows();
  for (const Block& b : blocks(partner, w)) {
    double* x = R.col(b.a).data();
    if (!b.pair) {
      for (Eigen::Index i = 0; i < m; ++i)
        x[i] *= b.c;
      continue;
    }
    double* y = R.col(b.a + 1).data();
    for (Eigen::Index i = 0; i < m; ++i) {
      const double xi = x[i], yi = y[i];
      x[i] = b.c * xi + b.s * yi;
      y[i] = b.c * yi - b.s * xi;
    }
  }
}

void add_pair_diagonal(const std::vector<Eigen::Index>& partner, const Eigen::VectorXcd& w,
                       Eigen::MatrixXd& R) {
  for (const Block& b : blocks(partner, w)) {
    R(b.a, b.a) += b.c;
    if (!b.pair)
      continue;
    R(b.a, b.a + 1) -= b.s;
    R(b.a + 1, b.a) += b.s;
    R(b.a + 1, b.a + 1) += b.c;
  }
}

}  // namespace midaas::synthesis
