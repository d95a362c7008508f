#include "adapt/synthesis/lqr/conjugate_pairs.hpp"

#include <numbers>
#include <vector>

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
constexpr double kInvRoot2 = 1.0 / std::numbers::sqrt2;

}  // namespace

ConjugatePairs::ConjugatePairs(const std::vector<Eigen::Index>& partner)
    : n_(static_cast<Eigen::Index>(partner.size())) {
  for (Eigen::Index i = 0; i < n_; ++i) {
    const Eigen::Index p = partner[static_cast<size_t>(i)];
    if (p < i)
      continue;
    first_.push_back(i);
    pair_.push_back(p != i);
  }
}

Eigen::VectorXd ConjugatePairs::to_real(const Eigen::VectorXcd& z) const {
  Eigen::VectorXd r(n_);
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    if (pair_[k]) {
      r(a) = std::numbers::sqrt2 * z(a).real();
      r(a + 1) = std::numbers::sqrt2 * z(a).imag();
    } else {
      r(a) = z(a).real();
    }
  }
  return r;
}

Eigen::VectorXcd ConjugatePairs::from_real(const Eigen::VectorXd& r) const {
  Eigen::VectorXcd z(n_);
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    if (pair_[k]) {
      z(a) = kInvRoot2 * cd(r(a), r(a + 1));
      z(a + 1) = std::conj(z(a));
    } else {
      z(a) = r(a);
    }
  }
  return z;
}

namespace {

// Per block (ConjugatePairs' order) the rotation [[c, -s], [s, c]] of D_w (s unused on a real
// eigenvalue).
struct Rotation {
  double c, s;
};

// (a, b) <- (c a - s b, s a + c b): a pair's rotation of two entries.
inline void rotate(double c, double s, double& a, double& b) {
  const double a1 = c * a - s * b, b1 = s * a + c * b;
  a = a1;
  b = b1;
}

// out <- D_x R D_y block by block, one loop per column block shape (1 or 2 columns), each block
// 1 x 1, 2 x 1, 1 x 2 or 2 x 2 (entries p q / r t): first the rows' rotation by D_x, then the
// columns' by D_y, the rotation by (c, -s) of each row's two entries (the arithmetic of two
// passes, in one).
template <bool kRows, bool kCols>
void scale_blocks(const std::vector<Eigen::Index>& first, const std::vector<char>& pair,
                  const std::vector<Rotation>& x, const Eigen::MatrixXd& R,
                  const std::vector<Rotation>& y, Eigen::MatrixXd& out) {
  const size_t blocks = first.size();
  for (size_t kc = 0; kc < blocks; ++kc) {
    const Eigen::Index b = first[kc];
    const double* r0 = R.col(b).data();
    double* o0 = out.col(b).data();
    if (!pair[kc]) {
      for (size_t kr = 0; kr < blocks; ++kr) {
        const Eigen::Index a = first[kr];
        double p = r0[a];
        if (!pair[kr]) {
          if constexpr (kRows)
            p *= x[kr].c;
          if constexpr (kCols)
            p *= y[kc].c;
          o0[a] = p;
          continue;
        }
        double r = r0[a + 1];
        if constexpr (kRows)
          rotate(x[kr].c, x[kr].s, p, r);
        if constexpr (kCols) {
          p *= y[kc].c;
          r *= y[kc].c;
        }
        o0[a] = p;
        o0[a + 1] = r;
      }
      continue;
    }
    const double* r1c = R.col(b + 1).data();
    double* o1 = out.col(b + 1).data();
    for (size_t kr = 0; kr < blocks; ++kr) {
      const Eigen::Index a = first[kr];
      double p = r0[a], q = r1c[a];
      if (!pair[kr]) {
        if constexpr (kRows) {
          p *= x[kr].c;
          q *= x[kr].c;
        }
        if constexpr (kCols)
          rotate(y[kc].c, -y[kc].s, p, q);
        o0[a] = p;
        o1[a] = q;
        continue;
      }
      double r = r0[a + 1], t = r1c[a + 1];
      if constexpr (kRows) {
        rotate(x[kr].c, x[kr].s, p, r);
        rotate(x[kr].c, x[kr].s, q, t);
      }
      if constexpr (kCols) {
        rotate(y[kc].c, -y[kc].s, p, q);
        rotate(y[kc].c, -y[kc].s, r, t);
      }
      o0[a] = p;
      o0[a + 1] = r;
      o1[a] = q;
      o1[a + 1] = t;
    }
  }
}

}  // namespace

void ConjugatePairs::scale(const Eigen::VectorXcd& x, const Eigen::MatrixXd& R,
                           const Eigen::VectorXcd& y, Eigen::MatrixXd& out) const {
  auto rotations = [this](const Eigen::VectorXcd& w) {
    std::vector<Rotation> r;
    if (w.size() == 0)
      return r;
    r.reserve(first_.size());
    for (const Eigen::Index a : first_)
      r.push_back({w(a).real(), w(a).imag()});
    return r;
  };
  const std::vector<Rotation> rx = rotations(x), ry = rotations(y);
  out.resize(R.rows(), R.cols());
  if (rx.empty() && ry.empty())
    out = R;
  else if (ry.empty())
    scale_blocks<true, false>(first_, pair_, rx, R, ry, out);
  else if (rx.empty())
    scale_blocks<false, true>(first_, pair_, rx, R, ry, out);
  else
    scale_blocks<true, true>(first_, pair_, rx, R, ry, out);
}

void ConjugatePairs::add_diagonal(const Eigen::VectorXcd& w, Eigen::MatrixXd& R) const {
  for (size_t k = 0; k < first_.size(); ++k) {
    const Eigen::Index a = first_[k];
    R(a, a) += w(a).real();
    if (!pair_[k])
      continue;
    R(a, a + 1) -= w(a).imag();
    R(a + 1, a) += w(a).imag();
    R(a + 1, a + 1) += w(a).real();
  }
}

}  // namespace midaas::synthesis
