#include "adapt/ssid/modal_form.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace midaas::ssid {

namespace {

using Index = Eigen::Index;

double frequency_key(std::complex<double> z) {
  return std::abs(std::log(z == 0.0 ? std::complex<double>(1e-300) : z));
}

}  // namespace

Result<RealModalForm> real_modal_form(const Eigen::MatrixXd& A, double condition_limit) {
  const Index n = A.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  if (es.info() != Eigen::Success) {
    return make_error("ssid", "eigenvalues of the identified A did not converge");
  }
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd vec = es.eigenvectors();
  struct Entry {
    Index k;
    bool pair;
  };
  std::vector<Entry> entries;
  for (Index k = 0; k < n; ++k) {
    if (lam(k).imag() > 0.0)
      entries.push_back({k, true});
    if (lam(k).imag() == 0.0)
      entries.push_back({k, false});
  }
  std::stable_sort(entries.begin(), entries.end(), [&](const Entry& a, const Entry& b) {
    return frequency_key(lam(a.k)) < frequency_key(lam(b.k));
  });
  RealModalForm out;
  out.T.resize(n, n);
  Index col = 0;
  for (const Entry& e : entries) {
    Eigen::VectorXcd v = vec.col(e.k);
    if (e.pair) {
      if (col + 2 > n)
        break;
      // Orthogonalise Re v and Im v (a complex rescaling of v) for a well-conditioned basis.
      const double a = v.real().squaredNorm(), b = v.imag().squaredNorm();
      const double c = v.real().dot(v.imag());
      const double phi = 0.5 * std::atan2(2 * c, a - b);
      v *= std::exp(std::complex<double>(0.0, -phi));
      v /= v.norm();
      out.T.col(col) = v.real();
      out.T.col(col + 1) = v.imag();
      out.blocks.push_back({col, 2, lam(e.k)});
      col += 2;
    } else {
      Eigen::VectorXd r = v.real();
      out.T.col(col) = r / r.norm();
      out.blocks.push_back({col, 1, std::complex<double>(lam(e.k).real(), 0.0)});
      col += 1;
    }
  }
  if (col != n)
    return make_error("ssid", "internal: eigenvalue pairing failed for the identified A");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(out.T);
  const Eigen::VectorXd sv = svd.singularValues();
  out.condition = sv(n - 1) > 0 ? sv(0) / sv(n - 1) : std::numeric_limits<double>::infinity();
  if (!(out.condition < condition_limit)) {
    std::ostringstream os;
    os << "the identified A is (nearly) defective: its eigenvector basis has condition "
       << out.condition << " (limit " << condition_limit << "); try another order";
    return make_error("ssid", os.str());
  }
  return out;
}

Eigen::MatrixXd block_diagonal(const std::vector<ModalBlock>& blocks, Index n) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (const ModalBlock& b : blocks) {
    const Index i = b.start;
    if (b.size == 1) {
      a(i, i) = b.pole.real();
    } else {
      a(i, i) = b.pole.real();
      a(i, i + 1) = b.pole.imag();
      a(i + 1, i) = -b.pole.imag();
      a(i + 1, i + 1) = b.pole.real();
    }
  }
  return a;
}

std::vector<double> modal_peak_gains(const std::vector<ModalBlock>& blocks,
                                     const Eigen::MatrixXd& Cw, const Eigen::MatrixXd& Bw) {
  using cd = std::complex<double>;
  std::vector<double> gains;
  for (const ModalBlock& b : blocks) {
    const cd z =
        b.size == 2 ? std::polar(1.0, std::arg(b.pole)) : cd(b.pole.real() >= 0.0 ? 1.0 : -1.0);
    const Eigen::MatrixXcd ab = block_diagonal({ModalBlock{0, b.size, b.pole}}, b.size).cast<cd>();
    const Eigen::MatrixXcd resolvent =
        (z * Eigen::MatrixXcd::Identity(b.size, b.size) - ab).inverse();
    const Eigen::MatrixXcd g = Cw.middleCols(b.start, b.size).cast<cd>() * resolvent *
                               Bw.middleRows(b.start, b.size).cast<cd>();
    gains.push_back(Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0));
  }
  return gains;
}

std::vector<std::size_t> select_dominant_modes(const std::vector<ModalBlock>& blocks,
                                               const std::vector<double>& dominance,
                                               const std::vector<char>& in_band, Index states) {
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (in_band[a] != in_band[b])
      return in_band[a] > in_band[b];
    return dominance[a] > dominance[b];
  });
  std::vector<char> keep(blocks.size(), 0);
  Index used = 0;
  for (const std::size_t j : order) {
    if (used + blocks[j].size <= states) {
      keep[j] = 1;
      used += blocks[j].size;
    }
  }
  if (used + 1 == states) {
    // One state short: trade the weakest kept real pole for the strongest pair left out.
    std::size_t weakest_real = blocks.size(), best_pair = blocks.size();
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      if (keep[*it] && blocks[*it].size == 1) {
        weakest_real = *it;
        break;
      }
    }
    for (const std::size_t j : order) {
      if (!keep[j] && blocks[j].size == 2) {
        best_pair = j;
        break;
      }
    }
    if (weakest_real < blocks.size() && best_pair < blocks.size()) {
      keep[weakest_real] = 0;
      keep[best_pair] = 1;
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    if (keep[j])
      out.push_back(j);
  }
  return out;
}

std::vector<PoleIssue> constrain_poles(std::vector<ModalBlock>& blocks,
                                       std::vector<Index>& kept_states, const IdentifyOptions& o) {
  std::vector<PoleIssue> issues;
  std::vector<ModalBlock> kept;
  std::vector<Index> states;
  Index next = 0;
  for (ModalBlock b : blocks) {
    const double r = std::abs(b.pole);
    if (b.size == 1 && b.pole.real() < 0.0) {
      std::ostringstream os;
      os << "negative real z = " << b.pole.real() << " (no continuous-time equivalent)";
      const bool drop = o.drop_negative_real;
      issues.push_back({b.pole, b.pole, os.str(), drop ? "removed" : "kept"});
      if (drop)
        continue;
    }
    if (r > o.max_pole_radius) {
      std::ostringstream os;
      os << (r > 1.0 ? "unstable" : "outside the allowed radius") << " |z| = " << r;
      PoleIssue issue{b.pole, b.pole, os.str(), "kept"};
      if (o.stability == StabilityConstraint::reflect) {
        // Keep the angle (the frequency), mirror the radius into the disc.
        b.pole *= std::min(1.0 / r, o.max_pole_radius) / r;
        issue.replaced = b.pole;
        issue.action = "reflected";
      }
      issues.push_back(issue);
    }
    for (int k = 0; k < b.size; ++k)
      states.push_back(kept_states[static_cast<std::size_t>(b.start + k)]);
    b.start = next;
    next += b.size;
    kept.push_back(b);
  }
  blocks = kept;
  kept_states = states;
  return issues;
}

}  // namespace midaas::ssid
