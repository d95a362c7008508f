// The assembled reference aircraft against its specification (issue 3) and its model document.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "adapt/lti/modal.hpp"
#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/aircraft/model_report.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "tests/plant_sim/doc_table.hpp"

namespace midaas::plant {
namespace {

const AircraftModel& model_for(const std::string& cfg, const std::string& cond) {
  static std::map<std::string, AircraftModel> cache;
  const std::string key = cfg + "/" + cond;
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto m = reference_aircraft(cfg, cond);
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
    it = cache.emplace(key, std::move(m).value()).first;
  }
  return it->second;
}

const StructuralMode& mode_named(const AircraftModel& m, const std::string& label) {
  for (const auto& mode : m.modes) {
    if (mode.label == label)
      return mode;
  }
  ADD_FAILURE() << "no mode " << label;
  return m.modes.front();
}

TEST(PlantModel, DimensionsAndNamesAsSpecified) {
  const AircraftModel& m = reference_aircraft();
  EXPECT_EQ(m.continuous.states(), 106);
  EXPECT_EQ(m.continuous.inputs(), 4);
  EXPECT_EQ(m.continuous.outputs(), 81);
  EXPECT_EQ(m.continuous.input_names, (std::vector<std::string>{"stabilator_cmd", "aileron_cmd",
                                                                "rudder_cmd", "throttle_cmd"}));
  EXPECT_EQ(m.continuous.output_names[0], "cg_p");
  EXPECT_EQ(m.continuous.output_names[3], "cg_u");
  EXPECT_EQ(m.continuous.output_names[80], "pilot_az");
  EXPECT_EQ(m.continuous.state_names.size(), 106u);
  EXPECT_GE(m.modes.size(), 12u);
  EXPECT_EQ(m.configuration, "full-stores");
  EXPECT_EQ(m.condition, "ref");
  EXPECT_TRUE(m.continuous.A.allFinite() && m.continuous.C.allFinite());
}

// Every pole the document tabulates for full stores at the reference condition is a pole of the
// assembled model (found independently by lti::modal_table), and vice versa for the structure.
void expect_matches_doc(const std::string& cfg, const std::string& cond) {
  const AircraftModel& m = model_for(cfg, cond);
  const test::DocTable doc = test::read_doc_table(cfg, cond);
  ASSERT_EQ(doc.modes.size(), m.modes.size())
      << "document " << test::doc_path() << " has no complete pole table for " << cfg << " " << cond
      << "; regenerate with `midaas model table --config " << cfg << " --condition " << cond
      << "`:\n"
      << pole_tables_markdown(m);
  const auto rows = lti::modal_table(m.continuous);
  for (std::size_t i = 0; i < doc.modes.size(); ++i) {
    const test::DocMode& d = doc.modes[i];
    EXPECT_EQ(d.label, m.modes[i].label);
    double best = 1e9;
    const lti::ModeRow* hit = nullptr;
    for (const auto& r : rows) {
      const double dist = std::abs(r.frequency_hz - d.hz) + 10 * std::abs(r.damping - d.damping);
      if (dist < best)
        best = dist, hit = &r;
    }
    ASSERT_NE(hit, nullptr);
    EXPECT_NEAR(hit->frequency_hz, d.hz, 0.002) << d.label << "\n" << pole_tables_markdown(m);
    EXPECT_NEAR(hit->damping, d.damping, 0.0002) << d.label;
  }
  ASSERT_FALSE(doc.rigid.empty());
  for (const test::DocRigid& d : doc.rigid) {
    bool found = false;
    for (const auto& r : rows) {
      found |= std::abs(r.magnitude_rad_s - d.magnitude) < 2e-4 * std::max(1.0, d.magnitude) &&
               std::abs(r.damping - d.damping) < 2e-4;
    }
    EXPECT_TRUE(found) << d.name << " |lambda| " << d.magnitude << " zeta " << d.damping;
  }
}

TEST(PlantModel, PolesMatchTheDocumentedTable) {
  expect_matches_doc("full-stores", "ref");
}
TEST(PlantModel, CleanPolesMatchTheDocumentedTable) {
  expect_matches_doc("clean", "ref");
}
TEST(PlantModel, AsymmetricPolesMatchTheDocumentedTable) {
  expect_matches_doc("asymmetric-store", "ref");
}
TEST(PlantModel, NearFlutterPolesMatchTheDocumentedTable) {
  expect_matches_doc("full-stores", "near-flutter");
}

// The paper's three problem modes, independently of the document.
TEST(PlantModel, ProblemModesAsInThePaper) {
  const AircraftModel& m = reference_aircraft();
  struct Expect {
    const char* label;
    Symmetry sym;
    double hz;
  };
  for (const Expect& e : {Expect{"wing 1st bending (A)", Symmetry::antisymmetric, 5.6},
                          Expect{"fuselage 1st lateral bending (A)", Symmetry::antisymmetric, 8.0},
                          Expect{"fuselage 1st vertical bending (S)", Symmetry::symmetric, 9.8}}) {
    const StructuralMode& s = mode_named(m, e.label);
    EXPECT_EQ(s.symmetry, e.sym) << e.label;
    EXPECT_NEAR(s.hz, e.hz, 0.25) << e.label;
    EXPECT_GE(s.damping, 0.01) << e.label;
    EXPECT_LE(s.damping, 0.03) << e.label;
  }
}

TEST(PlantModel, StructureLagsAndRigidBodyInTheirBands) {
  const AircraftModel& m = reference_aircraft();
  for (const auto& s : m.modes) {
    EXPECT_GE(s.nominal_hz, 5.0) << s.label;
    EXPECT_LE(s.nominal_hz, 40.0) << s.label;
    EXPECT_GE(s.nominal_damping, 0.01) << s.label;
    EXPECT_LE(s.nominal_damping, 0.04) << s.label;
    EXPECT_GT(s.damping, 0.0) << s.label << " is unstable at the reference condition";
  }
  // Aero lags: real, fast, heavily damped.
  Eigen::EigenSolver<Eigen::MatrixXd> es(m.continuous.A);
  int fast_real = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const auto p = es.eigenvalues()(i);
    EXPECT_LT(p.real(), 0.0);
    if (std::abs(p.imag()) < 1e-9 && -p.real() > 2 * std::numbers::pi * 20)
      ++fast_real;
  }
  EXPECT_GE(fast_real, static_cast<int>(m.modes.size()));
  // Classical bare-airframe rigid-body modes are all present.
  std::set<std::string> names;
  for (const auto& r : m.rigid_poles)
    names.insert(r.name);
  for (const char* n : {"short period", "phugoid", "dutch roll", "roll subsidence", "spiral"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}

// Rigid-body motion reads at the sensors as the kinematics of their positions say, at any flight
// condition, up to the quasi-static deformation a rigid-body mode carries (short period: 0.6 % of
// its output at ref, 1.8 % near flutter, where q is higher); the problem modes deform the airframe
// at the sensors, so half or more of their output lies outside (a stabilator mode, with no sensor
// on the stabilator, reads mostly as rigid).
TEST(PlantModel, RigidBodyOutputsSpanTheRigidModesAtTheSensors) {
  for (const char* cond : {"ref", "near-flutter"}) {
    SCOPED_TRACE(cond);
    const AircraftModel& m = model_for("full-stores", cond);
    const Eigen::MatrixXd r = m.rigid_body_outputs();
    ASSERT_EQ(r.rows(), m.continuous.outputs());
    ASSERT_EQ(r.cols(), 12);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(r);
    ASSERT_EQ(qr.rank(), 12) << "9 locations determine all 12 rigid-body quantities";
    const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r.rows(), 12);
    const auto outside = [&](const Eigen::VectorXcd& y) {
      return (y - q * (q.transpose() * y)).norm() / y.norm();
    };
    Eigen::EigenSolver<Eigen::MatrixXd> es(m.continuous.A);
    const auto output_of = [&](std::complex<double> pole) {
      Eigen::Index k = 0;
      (es.eigenvalues().array() - pole).abs().minCoeff(&k);
      return Eigen::VectorXcd(m.continuous.C * es.eigenvectors().col(k));
    };
    for (const auto& rb : m.rigid_poles)
      EXPECT_LT(outside(output_of(rb.pole)), 0.05) << rb.name;
    for (const char* label : {"wing 1st bending (A)", "fuselage 1st lateral bending (A)",
                              "fuselage 1st vertical bending (S)"}) {
      const StructuralMode& mode = mode_named(m, label);
      const std::complex<double> pole =
          std::polar(2 * std::numbers::pi * mode.hz, std::numbers::pi - std::acos(mode.damping));
      EXPECT_GT(outside(output_of(pole)), 0.5) << label;
    }
  }
}

// Response of every modal coordinate to a unit impulse on one input, via the eigenvectors:
// zero exactly when the input cannot reach that coordinate.
double modal_reach(const AircraftModel& m, int input, int mode) {
  // One eigendecomposition per model (the test asks 60 questions of each).
  struct Eig {
    Eigen::MatrixXcd X, Y;
  };
  static std::map<const AircraftModel*, Eig> cache;
  auto it = cache.find(&m);
  if (it == cache.end()) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(m.continuous.A);
    Eig e{es.eigenvectors(), {}};
    e.Y = e.X.inverse();
    it = cache.emplace(&m, std::move(e)).first;
  }
  const Eigen::MatrixXcd& X = it->second.X;
  const Eigen::MatrixXcd& Y = it->second.Y;
  const Eigen::VectorXcd yb = Y * m.continuous.B.col(input).cast<std::complex<double>>();
  double reach = 0;
  const int eta = m.layout.eta(mode);
  for (Eigen::Index k = 0; k < X.cols(); ++k)
    reach += std::abs(X(eta, k) * yb(k));
  return reach;
}

TEST(PlantModel, SymmetricModesAreNotExcitedByDifferentialAileronAndViceVersa) {
  const AircraftModel& m = reference_aircraft();
  double sym_from_ail = 0, anti_from_ail = 0, sym_from_stab = 0, anti_from_stab = 0;
  for (int i = 0; i < static_cast<int>(m.modes.size()); ++i) {
    const bool sym = m.modes[static_cast<std::size_t>(i)].symmetry == Symmetry::symmetric;
    (sym ? sym_from_ail : anti_from_ail) += modal_reach(m, 1, i);
    (sym ? sym_from_stab : anti_from_stab) += modal_reach(m, 0, i);
  }
  // Stated tolerance (plant_sim/README.md): cross-symmetry reach below 1e-8 of the direct one.
  EXPECT_LT(sym_from_ail, 1e-8 * anti_from_ail);
  EXPECT_LT(anti_from_stab, 1e-8 * sym_from_stab);
  EXPECT_GT(anti_from_ail, 0.0);
  // The asymmetric store breaks it, as it should.
  const AircraftModel& a = model_for("asymmetric-store", "ref");
  double asym_sym_from_ail = 0, asym_anti_from_ail = 0;
  for (int i = 0; i < static_cast<int>(a.modes.size()); ++i) {
    const bool sym = a.modes[static_cast<std::size_t>(i)].symmetry == Symmetry::symmetric;
    (sym ? asym_sym_from_ail : asym_anti_from_ail) += modal_reach(a, 1, i);
  }
  EXPECT_GT(asym_sym_from_ail, 1e-3 * asym_anti_from_ail);
}

TEST(PlantModel, SymmetricModesReadSymmetricAtLeftRightPairs) {
  const AircraftModel& m = reference_aircraft();
  const auto& C = m.continuous.C;
  for (const char* pair : {"wingtip", "vtail", "exhaust"}) {
    for (std::size_t i = 0; i < m.modes.size(); ++i) {
      const double s = m.modes[i].symmetry == Symmetry::symmetric ? 1.0 : -1.0;
      const int col = m.modes[i].eta_dot_state;
      for (int q = 0; q < 6; ++q) {  // rates p q r, velocities u v w
        const std::string qn = kQuantityNames[static_cast<std::size_t>(q)];
        const double l = C(m.output_index(std::string(pair) + "_l_" + qn), col);
        const double r = C(m.output_index(std::string(pair) + "_r_" + qn), col);
        // Mirror parity: u, w and q keep their sign, v, p and r change it.
        const double parity = (qn == "u" || qn == "w" || qn == "q") ? 1.0 : -1.0;
        EXPECT_NEAR(l, s * parity * r, 1e-12 + 1e-12 * std::abs(r))
            << pair << " " << qn << " " << m.modes[i].label;
      }
    }
  }
}

TEST(PlantModel, AccelerometersCarryDirectFeedThroughOnlyWherePhysical) {
  const AircraftModel& m = reference_aircraft();
  const auto& D = m.continuous.D;
  for (std::size_t i = 0; i < m.channels.size(); ++i) {
    const bool accel = m.channels[i].quantity_index >= 6;
    if (!accel) {
      EXPECT_EQ(D.row(static_cast<Eigen::Index>(i)).norm(), 0.0) << m.channels[i].name;
    }
  }
  EXPECT_GT(std::abs(D(m.output_index("wingtip_r_az"), 1)), 1e-9);  // aileron inertia at the tip
  EXPECT_EQ(D.col(3).norm(), 0.0);  // throttle acts through the engine lag
}

TEST(PlantModel, FlightConditionsMoveTowardsFlutter) {
  const char* label = "store pitch (S)";
  const double z_low = mode_named(model_for("full-stores", "low-q"), label).damping;
  const double z_ref = mode_named(model_for("full-stores", "ref"), label).damping;
  const double z_high = mode_named(model_for("full-stores", "high-q"), label).damping;
  const double z_flutter = mode_named(model_for("full-stores", "near-flutter"), label).damping;
  EXPECT_GT(z_low, 0.015);
  EXPECT_GT(z_ref, 0.015);
  EXPECT_LT(z_high, z_ref);
  EXPECT_LT(z_flutter, z_high);
  EXPECT_LT(std::abs(z_flutter), 0.005) << "near-flutter must be nearly neutral";
}

TEST(PlantModel, StoresConfigurationsChangeFrequenciesAndShapesNotByOneFactor) {
  const AircraftModel& full = reference_aircraft();
  const AircraftModel& clean = model_for("clean", "ref");
  std::vector<double> ratios;
  for (std::size_t i = 0; i < full.modes.size(); ++i) {
    ratios.push_back(clean.modes[i].hz / full.modes[i].hz);
  }
  const double store = clean.modes[2].hz / full.modes[2].hz;  // store pitch (S)
  EXPECT_GT(store, 1.05);
  EXPECT_LT(store, 1.20);
  EXPECT_GT(*std::max_element(ratios.begin(), ratios.end()) -
                *std::min_element(ratios.begin(), ratios.end()),
            0.05);
  // Shape change: the modal assurance criterion of the wing-tip response of the 1st wing
  // bending mode against its full-stores shape is below 1 - 1e-4 (a pure scaling gives 1).
  const int mode = 1;  // wing 1st bending (S)
  Eigen::VectorXd a(2 * 81), b(2 * 81);
  for (int l = 0; l < 9; ++l) {
    a.segment(6 * l, 6) = full.shapes[static_cast<std::size_t>(l)].col(mode);
    b.segment(6 * l, 6) = clean.shapes[static_cast<std::size_t>(l)].col(mode);
  }
  a.conservativeResize(54);
  b.conservativeResize(54);
  const double mac = std::pow(a.dot(b), 2) / (a.squaredNorm() * b.squaredNorm());
  EXPECT_LT(mac, 1.0 - 1e-4);
  EXPECT_GT(mac, 0.5);
}

TEST(PlantModel, WingDamageLowersWingModesAsymmetrically) {
  auto damaged = reference_aircraft("full-stores", "ref", DamageSpec{DamagedWing::left, 0.3});
  ASSERT_TRUE(damaged.ok()) << damaged.error().message;
  const AircraftModel& full = reference_aircraft();
  const double r = damaged->modes[0].nominal_hz / full.modes[0].nominal_hz;  // wing bending (A)
  EXPECT_NEAR(r, std::sqrt(1 - 0.3 * 0.45), 1e-12);
  // The left wing tip now moves more than the right one in that mode.
  const int l = damaged->output_index("wingtip_l_w"), rr = damaged->output_index("wingtip_r_w");
  const int col = damaged->modes[0].eta_dot_state;
  EXPECT_GT(std::abs(damaged->continuous.C(l, col)),
            1.2 * std::abs(damaged->continuous.C(rr, col)));
}

TEST(PlantModelConfig, BadConfigFilesGiveClearErrors) {
  const std::string good = [] {
    std::ifstream in(std::string(MIDAAS_SOURCE_DIR) + "/plant_sim/config/fa18c.json");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  ASSERT_TRUE(parse_aircraft_config(good, "fa18c.json").ok());
  {
    auto r = parse_aircraft_config("{\n  \"name\": \"x\",\n  \"mass\": ]\n}", "bad.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("bad.json:3:"), std::string::npos) << r.error().message;
  }
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    s.replace(pos, from.size(), to);
    auto r = parse_aircraft_config(s, "edited.json");
    EXPECT_FALSE(r.ok()) << from << " -> " << to;
    return r.ok() ? std::string() : r.error().message;
  };
  EXPECT_EQ(with("\"mass_kg\": 15109.0", "\"mass_kg\": -1"),
            "edited.json: mass_properties.mass_kg: must be > 0, got -1");
  EXPECT_NE(with("\"frequency_hz\": 5.6,", "\"frequency_hz\": \"fast\",")
                .find("modes[0].frequency_hz: must be a number"),
            std::string::npos);
  EXPECT_NE(
      with("\"symmetry\": \"antisymmetric\", \"group\": \"wing\",       \"frequency_hz\": 5.6",
           "\"symmetry\": \"sideways\", \"group\": \"wing\",       \"frequency_hz\": 5.6")
          .find("modes[0].symmetry"),
      std::string::npos);
  EXPECT_NE(with("\"Cm_q\": -4.0", "\"Cm_q\": 4.0").find("derivatives.Cm_q: must be negative"),
            std::string::npos);
  EXPECT_NE(with("\"default_condition\": \"ref\"", "\"default_condition\": \"moon\"")
                .find("default_condition: no flight condition named moon"),
            std::string::npos);
  auto missing = reference_aircraft("gear-down", "ref");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no stores configuration \"gear-down\""),
            std::string::npos);
}

}  // namespace
}  // namespace midaas::plant
