#include "adapt/synthesis/model/closed_loop.hpp"

#include <string>

namespace midaas::synthesis {
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

}  // namespace

Status check_model_shapes(const lti::StateSpace& sys, const std::string& where) {
  const Eigen::Index n = sys.A.rows();
  if (n == 0 || sys.A.cols() != n)
    return make_error(where, "A must be square, got " + dims(sys.A));
  if (sys.B.rows() != n || sys.B.cols() == 0) {
    return make_error(where,
                      "B must be " + std::to_string(n) + "xm with m > 0, got " + dims(sys.B));
  }
  if (sys.C.cols() != n || sys.C.rows() == 0) {
    return make_error(where,
                      "C must be px" + std::to_string(n) + " with p > 0, got " + dims(sys.C));
  }
  if (sys.D.rows() != sys.C.rows() || sys.D.cols() != sys.B.cols()) {
    return make_error(where, "D must be " + std::to_string(sys.C.rows()) + "x" +
                                 std::to_string(sys.B.cols()) + ", got " + dims(sys.D));
  }
  if (!sys.A.allFinite() || !sys.B.allFinite() || !sys.C.allFinite() || !sys.D.allFinite()) {
    return make_error(where, "A, B, C or D has non-finite entries");
  }
  if (!sys.input_names.empty() &&
      static_cast<Eigen::Index>(sys.input_names.size()) != sys.B.cols()) {
    return make_error(where, "input_names has " + std::to_string(sys.input_names.size()) +
                                 " entries for " + std::to_string(sys.B.cols()) + " inputs");
  }
  if (!sys.output_names.empty() &&
      static_cast<Eigen::Index>(sys.output_names.size()) != sys.C.rows()) {
    return make_error(where, "output_names has " + std::to_string(sys.output_names.size()) +
                                 " entries for " + std::to_string(sys.C.rows()) + " outputs");
  }
  return {};
}

Result<lti::StateSpace> close_loop(const lti::StateSpace& sys, const Eigen::MatrixXd& G) {
  if (G.rows() != sys.B.cols() || G.cols() != sys.C.rows()) {
    return make_error("close_loop", "gain must be " + std::to_string(sys.B.cols()) + "x" +
                                        std::to_string(sys.C.rows()) + ", got " + dims(G));
  }
  const Eigen::Index m = sys.B.cols();
  const Eigen::MatrixXd IGD = Eigen::MatrixXd::Identity(m, m) + G * sys.D;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(IGD);
  if (!lu.isInvertible())
    return make_error("close_loop", "I + G D is singular (algebraic loop)");
  const Eigen::MatrixXd E = lu.inverse();
  lti::StateSpace out = sys;
  const Eigen::MatrixXd EGC = E * G * sys.C;
  out.A = sys.A - sys.B * EGC;
  out.B = sys.B * E;
  out.C = sys.C - sys.D * EGC;
  out.D = sys.D * E;
  return out;
}

}  // namespace midaas::synthesis
