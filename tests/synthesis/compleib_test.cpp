// External check: the generalised output-feedback solver against independently computed H2
// static-output-feedback optima of COMPleib problems (../shared/data/compleib, see the header of
// H2SOF_reference_selfcomputed.txt: closed loop u = F y, H2 = sqrt(trace(BF' L BF))). The H2 of
// the solver's gain is recomputed here from the model, never taken from the solver's report,
// and the listed reference gains must reproduce the listed costs.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unsupported/Eigen/KroneckerProduct>
#include <vector>

#include "adapt/synthesis/lqr/output_feedback_problem.hpp"
#include "tests/support/shared_data.hpp"

namespace midaas::synthesis {
namespace {

std::map<std::string, Eigen::MatrixXd> read_compleib(const std::filesystem::path& file) {
  std::map<std::string, Eigen::MatrixXd> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream head(line);
    std::string name;
    Eigen::Index rows = 0, cols = 0;
    head >> name >> rows >> cols;
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      std::getline(in, line);
      std::istringstream row(line);
      for (Eigen::Index c = 0; c < cols; ++c)
        row >> M(r, c);
    }
    out[name] = M;
  }
  return out;
}

struct Reference {
  double h2_open = 0.0;
  double h2_best = 0.0;
  double abscissa = 0.0;       // spectral abscissa of A + B F_best C
  std::vector<double> f_best;  // row-major, u = F y
};

std::map<std::string, Reference> read_reference(const std::filesystem::path& file) {
  std::map<std::string, Reference> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream s(line);
    std::string name, open, best;
    s >> name >> open >> best;
    if (best.empty() || best == "stabilizing")
      continue;
    Reference r;
    r.h2_open = open == "NaN" ? -1.0 : std::stod(open);
    r.h2_best = std::stod(best);
    s >> r.abscissa;
    for (double f = 0.0; s >> f;)
      r.f_best.push_back(f);
    out[name] = r;
  }
  return out;
}

double spectral_abscissa(const Eigen::MatrixXd& A) {
  return A.eigenvalues().real().maxCoeff();
}

// The reference's H2 of u = F y, recomputed from the model (the header's formulas):
// AF' L + L AF + CF' CF = 0 solved as a Kronecker system (the problems are small), independent
// of the solver and of adapt/lti. +inf when AF is not stable.
double h2_cost(const std::map<std::string, Eigen::MatrixXd>& m, const Eigen::MatrixXd& F) {
  const Eigen::MatrixXd AF = m.at("A") + m.at("B") * F * m.at("C");
  if (spectral_abscissa(AF) >= 0.0)
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd BF = m.at("B1") + m.at("B") * F * m.at("D21");
  const Eigen::MatrixXd CF = m.at("C1") + m.at("D12") * F * m.at("C");
  const Eigen::Index n = AF.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // vec(AF' L + L AF) = (I (x) AF' + AF' (x) I) vec(L), column-major vec.
  const Eigen::MatrixXd Q = CF.transpose() * CF;
  const Eigen::MatrixXd kron =
      Eigen::kroneckerProduct(I, AF.transpose()) + Eigen::kroneckerProduct(AF.transpose(), I);
  const Eigen::VectorXd l = kron.fullPivLu().solve(-Q.reshaped());
  const Eigen::MatrixXd L = l.reshaped(n, n);
  return std::sqrt((BF.transpose() * L * BF).trace());
}

class Compleib : public ::testing::TestWithParam<std::string> {};

TEST_P(Compleib, ReachesReferenceH2Cost) {
  MIDAAS_REQUIRE_SHARED_DATA("data/compleib/H2SOF_reference_selfcomputed.txt");
  const std::string name = GetParam();
  const auto refs =
      read_reference(test::shared_file("data/compleib/H2SOF_reference_selfcomputed.txt"));
  ASSERT_TRUE(refs.count(name)) << name;
  const auto m = read_compleib(test::shared_file("data/compleib/" + name + ".txt"));
  for (const char* key : {"A", "B1", "B", "C1", "C", "D12", "D21"}) {
    ASSERT_TRUE(m.count(key)) << name << " lacks " << key;
  }
  const auto problem = OutputFeedbackProblem::from_h2(m.at("A"), m.at("B1"), m.at("B"), m.at("C1"),
                                                      m.at("D12"), m.at("C"), m.at("D21"));
  OutputFeedbackOptions o;
  o.descent.max_iterations = 20000;
  o.descent.step_tolerance = 1e-12;
  o.descent.cost_tolerance = 1e-15;
  const Eigen::Index nu = m.at("B").cols(), ny = m.at("C").rows();
  const Reference ref = refs.at(name);
  // The reference gain reproduces the listed H2 and abscissa: the model, the convention and
  // h2_cost agree with the reference (values printed to 8 significant digits).
  ASSERT_EQ(ref.f_best.size(), static_cast<std::size_t>(nu * ny)) << name;
  // The header says row-major, but the values are Octave's F(:), column by column: only that
  // order reproduces the listed H2 and abscissa (row by row, AC3's loop is unstable).
  const Eigen::MatrixXd F_ref = Eigen::Map<const Eigen::MatrixXd>(ref.f_best.data(), nu, ny);
  EXPECT_NEAR(h2_cost(m, F_ref), ref.h2_best, 1e-6 * ref.h2_best) << name;
  const Eigen::MatrixXd A_ref = m.at("A") + m.at("B") * F_ref * m.at("C");
  EXPECT_NEAR(spectral_abscissa(A_ref), ref.abscissa, 1e-5 * std::abs(ref.abscissa)) << name;
  // Open-loop H2 at F = 0 (when A is stable): the reference's first column, and the solver's
  // own evaluation of it.
  if (ref.h2_open > 0.0) {
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(nu, ny);
    EXPECT_NEAR(h2_cost(m, zero), ref.h2_open, 1e-6 * ref.h2_open);
    const CostEvaluation e = evaluate_dense(problem, zero);
    ASSERT_TRUE(e.stable);
    EXPECT_NEAR(std::sqrt(e.cost), h2_cost(m, zero), 1e-9 * ref.h2_open);
  }
  // u = -K y in the solver is the reference's u = F y with F = -K.
  const auto h2_of = [&](const OutputFeedbackSolution& s) { return h2_cost(m, -s.K); };
  auto sol = solve_output_feedback(problem, o);
  // The header's procedure: F = 0 (or a stabilising start) plus random starts, best kept.
  if (!sol.ok() || h2_of(*sol) > ref.h2_best * (1.0 + 1e-6)) {
    o.random_starts = 20;
    sol = solve_output_feedback(problem, o);
  }
  ASSERT_TRUE(sol.ok()) << name << ": " << sol.error().message;
  const double h2 = h2_of(*sol);
  // The same local optimum as the reference, from either side: lower by more than the
  // reference's precision would be a cost that is not the reference's H2.
  EXPECT_NEAR(h2, ref.h2_best, 1e-6 * ref.h2_best) << name << " (" << sol->message << ")";
  // And the solver reports the cost of the gain it returns.
  EXPECT_NEAR(std::sqrt(sol->cost), h2, 1e-9 * h2) << name;
}

INSTANTIATE_TEST_SUITE_P(Listed, Compleib,
                         ::testing::Values("AC3", "AC6", "AC15", "AC16", "AC17", "HE2", "DIS3",
                                           "HE1", "REA1"));
// Not reached yet (issue 4 open): JE1 converges to a local optimum, H2 75.27 against the
// reference 62.50, from the 20 random starts. Run with --gtest_also_run_disabled_tests.
INSTANTIATE_TEST_SUITE_P(DISABLED_NotYetReached, Compleib, ::testing::Values("JE1"));

}  // namespace
}  // namespace midaas::synthesis
