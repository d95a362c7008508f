#include "adapt/lti/state_space.hpp"

#include <cmath>
#include <sstream>

namespace midaas::lti {
namespace {

std::string shape(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s << m.rows() << " x " << m.cols();
  return s.str();
}

// First non-finite or too large entry, reported 1-based as MATLAB users read it.
Status check_entries(const Eigen::MatrixXd& m, const char* name, const std::string& where) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double x = m(i, j);
      if (!std::isfinite(x) || std::abs(x) > kLargestEntry) {
        std::ostringstream s;
        s << name << "(" << i + 1 << "," << j + 1 << ") is " << x
          << (std::isfinite(x) ? " (beyond 1e100: rescale the model's units)"
                               : " (every entry must be finite)");
        return make_error(where, s.str());
      }
    }
  }
  return {};
}

Status check_names(const std::vector<std::string>& names, Eigen::Index expected, const char* field,
                   const char* what, const std::string& where) {
  if (names.empty() || static_cast<Eigen::Index>(names.size()) == expected)
    return {};
  std::ostringstream s;
  s << field << " has " << names.size() << " entries but the model has " << expected << " " << what;
  return make_error(where, s.str());
}

}  // namespace

Status validate(const StateSpace& sys, const std::string& where) {
  const Eigen::Index n = sys.A.rows();
  if (sys.A.cols() != n)
    return make_error(where, "A must be square, it is " + shape(sys.A));
  if (sys.B.rows() != n) {
    return make_error(where, "B has " + std::to_string(sys.B.rows()) + " rows but A is " +
                                 shape(sys.A) + " (B must be n x m)");
  }
  if (sys.C.cols() != n) {
    return make_error(where, "C has " + std::to_string(sys.C.cols()) + " columns but A is " +
                                 shape(sys.A) + " (C must be p x n)");
  }
  if (sys.D.rows() != sys.C.rows() || sys.D.cols() != sys.B.cols()) {
    return make_error(where, "D is " + shape(sys.D) + " but C is " + shape(sys.C) + " and B is " +
                                 shape(sys.B) + " (D must be p x m)");
  }
  for (const auto& [m, name] : {std::pair{&sys.A, "A"}, std::pair{&sys.B, "B"},
                                std::pair{&sys.C, "C"}, std::pair{&sys.D, "D"}}) {
    if (Status s = check_entries(*m, name, where); !s)
      return s;
  }
  if (!std::isfinite(sys.Ts) || sys.Ts < 0.0) {
    std::ostringstream s;
    s << "Ts is " << sys.Ts << " (must be 0 for continuous time or a positive sample time)";
    return make_error(where, s.str());
  }
  if (Status s = check_names(sys.input_names, sys.B.cols(), "input_names", "inputs", where); !s) {
    return s;
  }
  if (Status s = check_names(sys.output_names, sys.C.rows(), "output_names", "outputs", where);
      !s) {
    return s;
  }
  return check_names(sys.state_names, n, "state_names", "states", where);
}

Status validate(const Disturbances& w, const StateSpace& sys, const std::string& where) {
  if (w.Bw.rows() != sys.A.rows() || w.Dw.rows() != sys.C.rows() || w.Bw.cols() != w.Dw.cols()) {
    return make_error(where, "Bw is " + shape(w.Bw) + " and Dw is " + shape(w.Dw) +
                                 " but the model has " + std::to_string(sys.A.rows()) +
                                 " states and " + std::to_string(sys.C.rows()) +
                                 " outputs (Bw must be n x q, Dw p x q)");
  }
  for (const auto& [m, name] : {std::pair{&w.Bw, "Bw"}, std::pair{&w.Dw, "Dw"}}) {
    if (Status s = check_entries(*m, name, where); !s)
      return s;
  }
  return check_names(w.names, w.count(), "disturbance_names", "disturbances", where);
}

Status validate_rigid_outputs(const Eigen::MatrixXd& r, const StateSpace& sys,
                              const std::string& where) {
  if (r.rows() != sys.C.rows()) {
    return make_error(where, "rigid_outputs is " + shape(r) + " but the model has " +
                                 std::to_string(sys.C.rows()) + " outputs (it must be p x k)");
  }
  if (Status s = check_entries(r, "rigid_outputs", where); !s)
    return s;
  if (rigid_output_basis(r).cols() == 0)
    return make_error(where, "rigid_outputs has no non-zero direction (" + shape(r) + ")");
  return {};
}

Eigen::MatrixXd rigid_output_basis(const Eigen::MatrixXd& r) {
  if (r.size() == 0)  // Eigen's QR reads past an empty matrix (a p x 0 rigid_outputs in a file)
    return Eigen::MatrixXd(r.rows(), 0);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(r);
  return qr.householderQ() * Eigen::MatrixXd::Identity(r.rows(), qr.rank());
}

StateSpace with_disturbance_inputs(const StateSpace& sys, const Disturbances& w) {
  const Eigen::Index m = sys.inputs(), q = w.count();
  if (w.Bw.cols() == 0 && w.Dw.cols() == 0)  // none declared: both may be 0 x 0, not n x 0
    return sys;
  StateSpace out = sys;
  out.B.conservativeResize(Eigen::NoChange, m + q);
  out.B.rightCols(q) = w.Bw;
  out.D.conservativeResize(Eigen::NoChange, m + q);
  out.D.rightCols(q) = w.Dw;
  if (!out.input_names.empty()) {
    for (Eigen::Index k = 0; k < q; ++k)
      out.input_names.push_back(disturbance_name(w, k));
  }
  return out;
}

Status split_disturbance_inputs(StateSpace& sys, Eigen::Index inputs, Disturbances& w) {
  if (inputs < 0 || inputs > sys.inputs()) {
    return make_error("split_disturbance_inputs", "asked for " + std::to_string(inputs) +
                                                      " inputs of a model with " +
                                                      std::to_string(sys.inputs()));
  }
  const Eigen::Index q = sys.inputs() - inputs;
  w.Bw = sys.B.rightCols(q);
  w.Dw = sys.D.rightCols(q);
  sys.B = sys.B.leftCols(inputs).eval();
  sys.D = sys.D.leftCols(inputs).eval();
  if (!sys.input_names.empty()) {
    w.names.assign(sys.input_names.begin() + inputs, sys.input_names.end());
    sys.input_names.resize(static_cast<size_t>(inputs));
  }
  return {};
}

std::string disturbance_name(const Disturbances& w, Eigen::Index k) {
  return w.names.empty() ? "disturbance " + std::to_string(k + 1) : w.names[static_cast<size_t>(k)];
}

}  // namespace midaas::lti
