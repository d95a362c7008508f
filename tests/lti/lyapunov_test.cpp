// Lyapunov / Stein / Sylvester solvers against the SLICOT SB03MD and SB03OD examples and random
// 106-state problems (the size of the flexible aircraft model).
#include "adapt/lti/lyapunov.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/shared_data.hpp"

namespace midaas::lti {
namespace {

// Whitespace-separated tokens of a SLICOT example data file after its heading line.
std::vector<std::string> data_tokens(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // "SB03MD EXAMPLE PROGRAM DATA"
  std::vector<std::string> tokens;
  for (std::string t; in >> t;)
    tokens.push_back(t);
  return tokens;
}

// Fortran list-directed READ ((M(I,J), J = 1,cols), I = 1,rows): row by row.
Eigen::MatrixXd take_rows(const std::vector<std::string>& tokens, size_t& at, Eigen::Index rows,
                          Eigen::Index cols) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j)
      m(i, j) = std::stod(tokens.at(at++));
  }
  return m;
}

// The n x n block printed after the line containing `title` in a SLICOT result file.
Eigen::MatrixXd result_block(const std::filesystem::path& file, const std::string& title,
                             Eigen::Index n, bool lower_triangular = false) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line.find(title) == std::string::npos) {
  }
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    std::getline(in, line);
    std::istringstream row(line);
    const Eigen::Index cols = lower_triangular ? i + 1 : n;
    for (Eigen::Index j = 0; j < cols; ++j)
      row >> m(i, j);
  }
  return m;
}

double result_scale(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find("Scaling factor =");
    if (eq != std::string::npos)
      return std::stod(line.substr(eq + 16));
  }
  return -1.0;
}

// The results are printed with 4 decimals (FORMAT F8.4).
constexpr double kPrinted = 0.5e-4;

TEST(LyapunovSlicot, SB03MDDiscreteExample) {
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/SB03MD.dat");
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/SB03MD.res");
  const auto dat = test::shared_file("data/slicot_examples/SB03MD.dat");
  const auto res = test::shared_file("data/slicot_examples/SB03MD.res");
  const auto t = data_tokens(dat);
  const Eigen::Index n = std::stoi(t.at(0));
  ASSERT_EQ(t.at(1), "D");  // DICO: discrete
  ASSERT_EQ(t.at(2), "N");  // FACT: A not factored
  ASSERT_EQ(t.at(3), "X");  // JOB: solution only
  ASSERT_EQ(t.at(4), "N");  // TRANA: op(A) = A
  size_t at = 5;
  const Eigen::MatrixXd A = take_rows(t, at, n, n);
  const Eigen::MatrixXd C = take_rows(t, at, n, n);
  const double scale = result_scale(res);
  ASSERT_GT(scale, 0.0);
  // SB03MD (DICO = 'D', TRANA = 'N') solves A^T X A - X = scale C, i.e. ours with A -> A^T and
  // Q = -scale C.
  auto X = solve_discrete_lyapunov(A.transpose(), -scale * C);
  ASSERT_TRUE(X.ok()) << X.error().message;
  const Eigen::MatrixXd expected = result_block(res, "The solution matrix X is", n);
  EXPECT_LT((*X - expected).cwiseAbs().maxCoeff(), kPrinted) << *X;
  EXPECT_LT(discrete_lyapunov_residual(A.transpose(), *X, -scale * C), 1e-14);
}

TEST(LyapunovSlicot, SB03ODContinuousCholeskyExample) {
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/SB03OD.dat");
  MIDAAS_REQUIRE_SHARED_DATA("data/slicot_examples/SB03OD.res");
  const auto dat = test::shared_file("data/slicot_examples/SB03OD.dat");
  const auto res = test::shared_file("data/slicot_examples/SB03OD.res");
  const auto t = data_tokens(dat);
  const Eigen::Index n = std::stoi(t.at(0));
  const Eigen::Index m = std::stoi(t.at(1));
  ASSERT_EQ(t.at(2), "C");  // DICO: continuous
  ASSERT_EQ(t.at(3), "N");  // FACT
  ASSERT_EQ(t.at(4), "N");  // TRANS: op(K) = K, B is m x n
  size_t at = 5;
  const Eigen::MatrixXd A = take_rows(t, at, n, n);
  const Eigen::MatrixXd B = take_rows(t, at, m, n);
  const double scale = result_scale(res);
  ASSERT_GT(scale, 0.0);
  // SB03OD (DICO = 'C', TRANS = 'N'): A^T X + X A = -scale^2 B^T B with X = U^T U.
  const Eigen::MatrixXd Q = scale * scale * B.transpose() * B;
  auto X = solve_continuous_lyapunov(A.transpose(), Q);
  ASSERT_TRUE(X.ok()) << X.error().message;
  const Eigen::MatrixXd expected = result_block(res, "The solution matrix X = op(U)'*op(U) is", n);
  EXPECT_LT((*X - expected).cwiseAbs().maxCoeff(), kPrinted) << *X;
  // The published factor: U^T is the lower Cholesky factor of X (positive diagonal).
  const Eigen::MatrixXd Ut =
      result_block(res, "The transpose of the Cholesky factor U is", n, true);
  const Eigen::LLT<Eigen::MatrixXd> llt(*X);
  ASSERT_EQ(llt.info(), Eigen::Success);
  EXPECT_LT((Eigen::MatrixXd(llt.matrixL()) - Ut).cwiseAbs().maxCoeff(), kPrinted);
}

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k)
    m.data()[k] = normal(rng);
  return m;
}

// A flexible-aircraft-like stable A: n = 106 with lightly damped modes from 0.5 to 3e4 rad/s
// (||A|| ~ 1e5), in a random basis with badly scaled states (what balancing is for).
Eigen::MatrixXd aeroelastic_like(Eigen::Index n, std::mt19937_64& rng) {
  Eigen::MatrixXd modal = Eigen::MatrixXd::Zero(n, n);
  std::uniform_real_distribution<double> log_w(std::log(0.5), std::log(3e4));
  std::uniform_real_distribution<double> zeta(0.005, 0.3);
  Eigen::Index k = 0;
  for (; k + 1 < n; k += 2) {
    const double w = std::exp(log_w(rng));
    const double z = zeta(rng);
    modal(k, k + 1) = 1.0;
    modal(k + 1, k) = -w * w;
    modal(k + 1, k + 1) = -2.0 * z * w;
  }
  if (k < n)
    modal(k, k) = -std::exp(log_w(rng));
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n) + 0.1 * random_matrix(n, n, rng);
  return T * modal * T.inverse();
}

// A random Hurwitz 106 x 106 A (spectrum in a disc around -1.5) and a rank-6 Q >= 0.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> random_stable_problem(std::mt19937_64& rng) {
  const Eigen::Index n = 106;
  const Eigen::MatrixXd A =
      random_matrix(n, n, rng) / std::sqrt(double(n)) - 1.5 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd G = random_matrix(n, 6, rng);
  return {A, G * G.transpose()};
}

TEST(LyapunovRandom, Continuous106StatesRelativeResidual) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    const auto [A, Q] = random_stable_problem(rng);
    auto X = solve_continuous_lyapunov(A, Q);
    ASSERT_TRUE(X.ok()) << X.error().message;
    EXPECT_LT(continuous_lyapunov_residual(A, *X, Q), 1e-10) << "seed " << seed;
    EXPECT_EQ(*X, X->transpose());
    // A stable and Q >= 0 make X positive semidefinite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(*X).eigenvalues().minCoeff(),
              -1e-10 * X->norm());
  }
}

TEST(LyapunovRandom, ContinuousAeroelasticScaleWithAndWithoutBalancing) {
  std::mt19937_64 rng(42);
  const Eigen::Index n = 106;
  const Eigen::MatrixXd A = aeroelastic_like(n, rng);
  ASSERT_GT(A.norm(), 1e5);
  const Eigen::MatrixXd G = random_matrix(n, 4, rng);
  const Eigen::MatrixXd Q = G * G.transpose();
  for (const bool balance : {true, false}) {
    LyapunovOptions options;
    options.balance = balance;
    auto X = solve_continuous_lyapunov(A, Q, options);
    ASSERT_TRUE(X.ok()) << X.error().message;
    EXPECT_LT(continuous_lyapunov_residual(A, *X, Q), 1e-10) << "balance " << balance;
  }
}

TEST(LyapunovRandom, Discrete106StatesRelativeResidual) {
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    std::mt19937_64 rng(seed);
    const Eigen::Index n = 106;
    Eigen::MatrixXd A = random_matrix(n, n, rng);
    const double radius = A.eigenvalues().cwiseAbs().maxCoeff();
    A *= 0.97 / radius;
    const Eigen::MatrixXd G = random_matrix(n, 5, rng);
    const Eigen::MatrixXd Q = G * G.transpose();
    auto X = solve_discrete_lyapunov(A, Q);
    ASSERT_TRUE(X.ok()) << X.error().message;
    EXPECT_LT(discrete_lyapunov_residual(A, *X, Q), 1e-10) << "seed " << seed;
    EXPECT_EQ(*X, X->transpose());
  }
}

TEST(LyapunovRandom, DiscreteOfSampledAeroelasticModel) {
  std::mt19937_64 rng(5);
  const Eigen::Index n = 106;
  const Eigen::MatrixXd Ac = aeroelastic_like(n, rng);
  const Eigen::MatrixXd A = (Ac * 0.004).exp();  // 250 Hz sampling
  const Eigen::MatrixXd G = random_matrix(n, 3, rng);
  const Eigen::MatrixXd Q = G * G.transpose();
  auto X = solve_discrete_lyapunov(A, Q);
  ASSERT_TRUE(X.ok()) << X.error().message;
  EXPECT_LT(discrete_lyapunov_residual(A, *X, Q), 1e-10);
}

// Small dense oracle (vec(A X + X A^T) = (I kron A + A kron I) vec X) only to check the
// quasi-triangular paths on an example with 2 x 2 Schur blocks next to 1 x 1 ones.
TEST(Lyapunov, MatchesKroneckerOracleOnMixedBlocks) {
  Eigen::MatrixXd A(5, 5);
  A << -1, 2, 0, 0.3, 0, -3, -1, 0.5, 0, 0.1, 0, 0, -2, 0, 0.2, 0.4, 0, 0, -0.5, 4, 0, 0.2, 0, -4,
      -0.5;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(5, 5);
  Q(0, 3) = Q(3, 0) = 0.4;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(5, 5);
  Eigen::MatrixXd Kc(25, 25), Kd(25, 25);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      Kc.block(5 * i, 5 * j, 5, 5) = I(i, j) * A + A(i, j) * I;
      Kd.block(5 * i, 5 * j, 5, 5) = A(i, j) * (A * 0.3) * 0.3;
    }
  }
  Kd -= Eigen::MatrixXd::Identity(25, 25);
  const Eigen::VectorXd xc = Kc.fullPivLu().solve(-Q.reshaped());
  const Eigen::VectorXd xd = Kd.fullPivLu().solve(-Q.reshaped());
  auto Xc = solve_continuous_lyapunov(A, Q);
  auto Xd = solve_discrete_lyapunov(0.3 * A, Q);
  ASSERT_TRUE(Xc.ok()) << Xc.error().message;
  ASSERT_TRUE(Xd.ok()) << Xd.error().message;
  EXPECT_LT((Xc->reshaped() - xc).norm(), 1e-12 * xc.norm());
  EXPECT_LT((Xd->reshaped() - xd).norm(), 1e-12 * xd.norm());
}

// The covariance solve reads stability from its own Schur form: the same X as the plain solve for
// a Hurwitz A, none for an unstable one (here without a unique solution either: 2 + (-2) = 0) or
// one with an integrator.
TEST(Lyapunov, StableSolveIsThePlainSolveAndRefusesUnstableMatrices) {
  std::mt19937_64 rng(5);
  const auto [A, Q] = random_stable_problem(rng);
  auto plain = solve_continuous_lyapunov(A, Q);
  auto stable = solve_stable_continuous_lyapunov(A, Q);
  ASSERT_TRUE(plain.ok() && stable.ok());
  ASSERT_TRUE(stable->has_value());
  EXPECT_EQ(**stable, *plain);
  Eigen::MatrixXd U(2, 2);
  U << 0, 1, 0, -1;  // integrator: lambda = 0
  for (const Eigen::MatrixXd& M : {Eigen::MatrixXd(Eigen::Vector2d(2.0, -2.0).asDiagonal()), U}) {
    auto none = solve_stable_continuous_lyapunov(M, Eigen::MatrixXd::Identity(2, 2));
    ASSERT_TRUE(none.ok()) << none.error().message;
    EXPECT_FALSE(none->has_value());
  }
}

TEST(Lyapunov, IntegratorHasNoUniqueContinuousSolution) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, 0, -1;  // rigid-body integrator: lambda = 0
  auto X = solve_continuous_lyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_FALSE(X.ok());
  EXPECT_NE(X.error().message.find("no unique solution"), std::string::npos) << X.error().message;
}

TEST(Lyapunov, MirroredPolesHaveNoUniqueContinuousSolution) {
  const Eigen::MatrixXd A = Eigen::Vector2d(2.0, -2.0).asDiagonal();
  auto X = solve_continuous_lyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_FALSE(X.ok());
  EXPECT_NE(X.error().message.find("sum is 0"), std::string::npos) << X.error().message;
}

TEST(Lyapunov, ReciprocalPolesHaveNoUniqueDiscreteSolution) {
  const Eigen::MatrixXd A = Eigen::Vector2d(2.0, 0.5).asDiagonal();
  auto X = solve_discrete_lyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_FALSE(X.ok());
  EXPECT_NE(X.error().message.find("product is 1"), std::string::npos) << X.error().message;
}

TEST(Lyapunov, RejectsBadShapesAndAsymmetricQ) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(3, 3);
  auto wrong = solve_continuous_lyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("Q is 2 x 2 but A is 3 x 3"), std::string::npos);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  Q(0, 1) = 1.0;
  auto asym = solve_discrete_lyapunov(0.5 * A, Q);
  ASSERT_FALSE(asym.ok());
  EXPECT_NE(asym.error().message.find("not symmetric"), std::string::npos);
  Eigen::MatrixXd Anan = A;
  Anan(1, 1) = std::nan("");
  EXPECT_FALSE(solve_continuous_lyapunov(Anan, Eigen::MatrixXd::Identity(3, 3)).ok());
}

TEST(Sylvester, MatchesKroneckerOracle) {
  std::mt19937_64 rng(11);
  const Eigen::MatrixXd A = random_matrix(4, 4, rng) - 3.0 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd B = random_matrix(3, 3, rng) - 3.0 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd C = random_matrix(4, 3, rng);
  // vec(A X + X B) = (I3 kron A + B^T kron I4) vec X
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(12, 12);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      K.block(4 * i, 4 * j, 4, 4) =
          (i == j ? 1.0 : 0.0) * A + B(j, i) * Eigen::MatrixXd::Identity(4, 4);
    }
  }
  const Eigen::VectorXd expected = K.fullPivLu().solve(C.reshaped());
  auto X = solve_sylvester(A, B, C);
  ASSERT_TRUE(X.ok()) << X.error().message;
  EXPECT_LT((X->reshaped() - expected).norm(), 1e-12 * expected.norm());
  auto bad = solve_sylvester(A, B, Eigen::MatrixXd::Zero(3, 3));
  EXPECT_FALSE(bad.ok());
}

}  // namespace
}  // namespace midaas::lti
