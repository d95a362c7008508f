// The reference aircraft flown by plant_sim's ScenarioRunner (plant_sim/scenarios/
// identification.json: pilot tracking task, light turbulence, sensor noise) with the
// identification experiment of plant_sim/scenarios/identification_experiment.json: band-limited
// random excitation generated on the flight-computer side and added at the three surface
// commands (broadband to 10.5 Hz plus a 0.6 Hz low band). The identified 30th-order model must
// carry the three problem modes (5.6 A, 8.0 A, 9.8 S Hz) within 1 % in frequency and 0.01 in
// damping ratio and the rigid-body poles (paper Figure 9), open loop and with the fcs SAS closed in
// lockstep (closed-loop data: the excitation record is the instrument).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "adapt/lti/discretize.hpp"
#include "adapt/lti/modal.hpp"
#include "adapt/ssid/excitation.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/sas/stability_augmentation.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/sim/scenario.hpp"
#ifdef MIDAAS_SSID_HAVE_SYNTHESIS
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/pole_tracking.hpp"
#endif

namespace midaas::ssid {
namespace {

using Eigen::Index;
constexpr Index kSurfaces = 3;  // stabilator, aileron, rudder commands
constexpr double kProblemHz[] = {5.6, 8.0, 9.8};

struct Experiment {
  double seconds = 20;
  ExcitationDesign excitation;
  IdentifyOptions options;
};

const Experiment& experiment() {
  static const Experiment e = [] {
    const std::string file =
        MIDAAS_SOURCE_DIR "/plant_sim/scenarios/identification_experiment.json";
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const auto j = nlohmann::json::parse(text.str());
    Experiment x;
    x.seconds = j.at("seconds").get<double>();
    auto exc = excitation_from_json(j.at("excitation").dump(), file);
    EXPECT_TRUE(exc.ok()) << exc.error().message;
    auto opt = read_options(MIDAAS_SOURCE_DIR "/plant_sim/scenarios/" +
                            j.at("identify_options").get<std::string>());
    EXPECT_TRUE(opt.ok()) << opt.error().message;
    if (exc.ok())
      x.excitation = *exc;
    if (opt.ok())
      x.options = *opt;
    // The reduction band is the excitation's: above it the experiment does not determine a
    // mode's input coupling.
    EXPECT_EQ(x.options.reduction_band_hz, x.excitation.bandwidth_hz);
    return x;
  }();
  return e;
}

plant::Scenario identification_scenario() {
  auto sc = plant::load_scenario(MIDAAS_SOURCE_DIR "/plant_sim/scenarios/identification.json");
  EXPECT_TRUE(sc.ok()) << sc.error().message;
  return sc.ok() ? *sc : plant::Scenario{};
}

// The reference aircraft in `configuration` at the identification scenario's condition (a build
// error fails the test that asked; the default aircraft stands in so that it can go on).
plant::AircraftModel aircraft_in(const std::string& configuration) {
  auto m = plant::reference_aircraft(configuration, identification_scenario().condition);
  EXPECT_TRUE(m.ok()) << m.error().message;
  return m.ok() ? *m : plant::reference_aircraft();
}

const plant::AircraftModel& truth_model() {
  static const plant::AircraftModel model = aircraft_in(identification_scenario().configuration);
  return model;
}

struct Record {
  double ts = 0;
  Eigen::MatrixXd u;  // surface commands the actuators received (pilot + excitation + SAS)
  Eigen::MatrixXd r;  // what the flight computer added from outside the loop (excitation + pilot)
  Eigen::MatrixXd y;
  // Samples with a surface at its actuator rate limit: there the surface does not follow the
  // command u, so the linear model from u is violated (per surface).
  std::array<Index, kSurfaces> rate_limited{};
};

// Flies the scenario. u(k) is the command the actuators hold over [t_k, t_k+1], y(k) the sensor
// frame at t_k (the one the flight computer holds when it computes u(k)). With `sas`, the fcs
// SAS closes its rate loops on y(k) in lockstep, as FlightLoop::step does.
Record fly(bool sas, std::uint64_t seed) {
  const Experiment& x = experiment();
  auto sc = identification_scenario();
  sc.options.seed = seed;
  sc.excitation.rms_rad = 0.0;  // the excitation is the flight computer's (below)
  auto run = plant::ScenarioRunner::create(plant::reference_aircraft_config(), sc);
  EXPECT_TRUE(run.ok()) << run.error().message;
  if (!run.ok())
    return {};
  const double ts = run->simulator().frame_period();
  const auto n = static_cast<Index>(std::lround(x.seconds / ts));
  const Index p = run->simulator().model().continuous.outputs();
  ExcitationDesign design = x.excitation;
  design.seed += 1000 * seed;
  auto exc = band_limited_excitation(design, n, ts);
  EXPECT_TRUE(exc.ok()) << exc.error().message;
  if (!exc.ok() || exc->cols() != kSurfaces)
    return {};

  auto cfg = fcs::load_fcs_config(MIDAAS_FCS_DEFAULT_CONFIG);
  EXPECT_TRUE(cfg.ok()) << cfg.error().message;
  fcs::SasConfig sas_config = cfg.ok() ? cfg->sas : fcs::SasConfig{};
  sas_config.auto_throttle = false;  // the throttle is not an identification input
  fcs::StabilityAugmentation augmentation;
  augmentation.configure(sas_config, ts);
  std::array<bool, fcs::kMaxSensors> valid{};
  valid.fill(true);
  const std::array<fcs::Saturation, fcs::kInputs> sat{};
  const std::array<bool, fcs::kInputs> held{};
  fcs::SasOutput out;

  Record r{ts, Eigen::MatrixXd(n, kSurfaces), Eigen::MatrixXd(n, kSurfaces), Eigen::MatrixXd(n, p)};
  Eigen::VectorXd y = Eigen::VectorXd::Zero(p);
  for (Index k = 0; k < n; ++k) {
    plant::Commands c;
    for (Index j = 0; j < kSurfaces; ++j)
      c.surface[static_cast<std::size_t>(j)] = (*exc)(k, j);
    if (sas) {
      augmentation.step(fcs::Stick{}, y.data(), valid.data(), sat, held, out);
      for (Index j = 0; j < kSurfaces; ++j)
        c.surface[static_cast<std::size_t>(j)] += out.feedback[static_cast<std::size_t>(j)];
    }
    r.y.row(k) = y.transpose();
    y = run->step(c).values;
    r.u.row(k) = run->simulator().applied_input().head(kSurfaces).transpose();
    for (Index j = 0; j < kSurfaces; ++j) {
      const auto surface = static_cast<plant::Surface>(j);
      const double rate = run->simulator().state()(truth_model().layout.surface_rate(surface));
      const double limit = truth_model().actuators[static_cast<std::size_t>(j)].rate_limit_rad_s;
      r.rate_limited[static_cast<std::size_t>(j)] += std::abs(rate) >= limit ? 1 : 0;
      r.r(k, j) = (*exc)(k, j) + run->last_pilot().surface[static_cast<std::size_t>(j)];
    }
  }
  return r;
}

// Open loop: MOESP on (u, y). Closed loop: the external record r is the instrument.
Result<Identification> identify_aircraft(const Record& r, bool closed_loop) {
  IdentifyOptions o = experiment().options;
  if (!closed_loop)
    return identify(io_of(r.u, r.y), r.ts, o);
  Eigen::MatrixXd ru(r.u.rows(), 2 * kSurfaces);
  ru << r.r, r.u;
  o.excitation_channels = kSurfaces;
  return identify(io_of(ru, r.y), r.ts, o);
}

const plant::StructuralMode& nearest_mode(const plant::AircraftModel& ac, double hz) {
  const plant::StructuralMode* truth = &ac.modes.front();
  for (const auto& m : ac.modes) {
    if (std::abs(m.hz - hz) < std::abs(truth->hz - hz))
      truth = &m;
  }
  return *truth;
}

struct Flight {
  Record record;
  Result<Identification> id = make_error("ssid test", "not flown");
};

// Every check runs on three noise realisations (turbulence, sensor noise, pilot and excitation
// seeds) per loop type, so a pass is not one lucky record. MIDAAS_SSID_SEEDS=first-last flies
// another range (the README's seeds 1-14 and 15-28 runs).
std::vector<std::uint64_t> seeds() {
  std::uint64_t first = 1, last = 3;
  if (const char* env = std::getenv("MIDAAS_SSID_SEEDS")) {
    unsigned long a = 0, b = 0;
    char rest = 0;
    if (std::sscanf(env, "%lu-%lu%c", &a, &b, &rest) != 2 || a < 1 || a > b) {
      std::fprintf(stderr, "MIDAAS_SSID_SEEDS=%s: expected first-last with 1 <= first <= last\n",
                   env);
      std::exit(2);  // the cases are registered from this list: no test can report it
    }
    first = a, last = b;
  }
  std::vector<std::uint64_t> out;
  for (std::uint64_t k = first; k <= last; ++k)
    out.push_back(k);
  return out;
}

struct Case {
  bool closed_loop = false;
  std::uint64_t seed = 1;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << (c.closed_loop ? "closed loop" : "open loop") << " seed " << c.seed;
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  return std::string(info.param.closed_loop ? "ClosedLoopSas" : "OpenLoop") + "Seed" +
         std::to_string(info.param.seed);
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const bool closed : {false, true}) {
    for (const std::uint64_t seed : seeds())
      out.push_back({closed, seed});
  }
  return out;
}

// One flight and identification per case, shared by the tests below.
const Flight& flight(const Case& c) {
  static std::map<std::pair<bool, std::uint64_t>, Flight> flights;
  const auto key = std::make_pair(c.closed_loop, c.seed);
  auto it = flights.find(key);
  if (it == flights.end()) {
    Flight f{fly(c.closed_loop, c.seed)};
    f.id = identify_aircraft(f.record, c.closed_loop);
    it = flights.emplace(key, std::move(f)).first;
  }
  return it->second;
}

std::string label_of(const Case& c) {
  return std::string(c.closed_loop ? "closed loop" : "open loop") + " seed " +
         std::to_string(c.seed);
}

void check_problem_modes(const Case& c) {
  const auto& ac = truth_model();
  const std::string label = label_of(c);
  const auto& id = flight(c).id;
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(id->order, 30);
  const auto rows = lti::modal_table(id->model);
  const auto& lim = flight(c).record.rate_limited;
  std::printf(
      "[%s] s = %ld, subspace order %ld -> %ld states, %zu pole issues, %.3f s; samples "
      "at the rate limit: stabilator %ld aileron %ld rudder %ld of %ld\n",
      label.c_str(), static_cast<long>(id->block_rows), static_cast<long>(id->svd_order),
      static_cast<long>(id->order), id->pole_issues.size(),
      id->seconds_correlation + id->seconds_subspace + id->seconds_least_squares,
      static_cast<long>(lim[0]), static_cast<long>(lim[1]), static_cast<long>(lim[2]),
      static_cast<long>(flight(c).record.u.rows()));
  for (const double hz : kProblemHz) {
    const plant::StructuralMode& truth = nearest_mode(ac, hz);
    lti::ModeRow t;
    t.pole = truth.pole;
    t.frequency_hz = truth.hz;
    t.damping = truth.damping;
    const auto mm = match_modes({t}, rows);
    ASSERT_EQ(mm.size(), 1u);
    std::printf("[%s] %-36s truth %.4f Hz zeta %.4f | id %.4f Hz zeta %.4f | %+.3f %% %+.4f\n",
                label.c_str(), truth.label.c_str(), truth.hz, truth.damping,
                mm[0].identified.frequency_hz, mm[0].identified.damping,
                mm[0].frequency_error_percent, mm[0].damping_error);
    EXPECT_LT(std::abs(mm[0].frequency_error_percent), 1.0) << truth.label;
    EXPECT_LT(std::abs(mm[0].damping_error), 0.01) << truth.label;
  }
}

// Every rigid-body pole of the truth has an identified pole near it: within 10 %, or, for a
// pole slower than one cycle over the record (phugoid, spiral), within the record's frequency
// resolution 2 pi / T. Each line also prints the nearest pole of the unreduced (subspace-order)
// model: a miss there is the subspace step's, not the reduction's.
void check_rigid_body(const Case& c) {
  const auto& ac = truth_model();
  const std::string label = label_of(c);
  const auto& f = flight(c);
  ASSERT_TRUE(f.id.ok()) << f.id.error().message;
  const double record_s = f.record.ts * static_cast<double>(f.record.u.rows());
  const auto rows = lti::modal_table(f.id->model);
  for (const auto& rb : ac.rigid_poles) {
    lti::ModeRow t;
    t.pole = rb.pole;
    t.frequency_hz = rb.hz;
    t.damping = rb.damping;
    const auto mm = match_modes({t}, rows);
    const double rel = std::abs(mm[0].identified.pole - rb.pole) / std::abs(rb.pole);
    const double miss = std::abs(mm[0].identified.pole - rb.pole);
    std::complex<double> unreduced(std::numeric_limits<double>::infinity());
    for (const auto z : f.id->unconstrained_poles) {
      const std::complex<double> sz = std::log(z) / f.record.ts;
      if (std::abs(sz - rb.pole) < std::abs(unreduced - rb.pole))
        unreduced = sz;
    }
    std::printf(
        "[%s] rigid %-22s truth %9.4f%+9.4fi | id %9.4f%+9.4fi | rel %.3f | order %ld: "
        "%9.4f%+9.4fi\n",
        label.c_str(), rb.name.c_str(), rb.pole.real(), rb.pole.imag(),
        mm[0].identified.pole.real(), mm[0].identified.pole.imag(), rel,
        static_cast<long>(f.id->svd_order), unreduced.real(), unreduced.imag());
    if (std::abs(rb.pole) * record_s < 2 * M_PI) {
      EXPECT_LT(miss, 2 * M_PI / record_s) << "rigid " << rb.name;
    } else {
      EXPECT_LT(rel, 0.10) << "rigid " << rb.name;
    }
  }
}

class AircraftIdentification : public testing::TestWithParam<Case> {};

TEST_P(AircraftIdentification, ThirtyStatesCarryTheProblemModes) {
  check_problem_modes(GetParam());
}

TEST_P(AircraftIdentification, RigidBodyPolesIdentified) {
  check_rigid_body(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Flights, AircraftIdentification, testing::ValuesIn(all_cases()),
                         case_name);

#ifdef MIDAAS_SSID_HAVE_SYNTHESIS
// Paper Figure 10 for the modes a static blend can damp safely on this aircraft: MIDAAS gains for
// 5.58 and 8.01 Hz synthesised on each flight's identified model, applied to the truth, damp both
// to zeta >= 0.08, leave every rigid-body pole within 2 % and the closed loop stable. The blends
// keep out the rigid-body output directions of the sensor positions (`midaas synth
// --rigid-outputs`). Without them they keep out the identified model's own rigid modes, which a
// 20 s record determines poorly: on these 6 flights none passes, the spiral moving 2.7-173 %
// (unstable on one). 9.80 Hz is not among the modes: designed on the identified model it reaches
// only zeta 0.060-0.072 on the truth (adapt/ssid/README.md), and with the gusts kept out, which
// flying in turbulence needs, it is unreachable even on the truth (adapt/synthesis/README.md).
class AircraftFigure10 : public testing::TestWithParam<Case> {};

synthesis::SynthesisOptions figure10_options() {
  synthesis::SynthesisOptions so;
  so.targets.frequencies_hz = {kProblemHz[0], kProblemHz[1]};
  return so;
}

// The 5.58 + 8.01 Hz gains designed on the flight's identified model, the rigid-body output
// directions of the sensor positions kept out (or not: the contrast the test prints).
Result<synthesis::GainSet> figure10_gains(const Case& c, bool keep_rigid_outputs_out = true) {
  const auto& ac = truth_model();
  const auto& id = flight(c).id;
  if (!id.ok())
    return id.error();
  auto cont = lti::d2c(id->model);
  if (!cont.ok())
    return cont.error();
  cont->input_names = {"stabilator_cmd", "aileron_cmd", "rudder_cmd"};
  cont->output_names = ac.continuous.output_names;
  return synthesis::synthesize(
      *cont, figure10_options(), {},
      keep_rigid_outputs_out ? ac.rigid_body_outputs() : Eigen::MatrixXd{});
}

Eigen::MatrixXd over_truth_inputs(const synthesis::GainSet& gains) {
  const auto& ac = truth_model();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(ac.continuous.inputs(), ac.continuous.outputs());
  g.topRows(kSurfaces) = gains.G;
  return g;
}

// Largest real part of the truth's closed-loop poles with G.
double truth_abscissa(const Eigen::MatrixXd& g, std::complex<double>* at = nullptr) {
  auto cl = synthesis::close_loop(truth_model().continuous, g);
  EXPECT_TRUE(cl.ok()) << (cl.ok() ? "" : cl.error().message);
  if (!cl.ok())
    return std::numeric_limits<double>::infinity();
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(cl->A).eigenvalues();
  Index k = 0;
  poles.real().maxCoeff(&k);
  if (at)
    *at = poles(k);
  return poles(k).real();
}

// The nominal model of other stores (clean) at the same condition: the model a flight computer
// can check a set designed on an identified model against (closed-loop stability), as `midaas
// synth --check-on` does.
const plant::AircraftModel& other_stores_model() {
  static const plant::AircraftModel model = aircraft_in("clean");
  return model;
}

// The targets' and the rigid-body poles of the truth, open loop and with G (followed from G = 0).
struct TruthPole {
  std::string name;
  std::complex<double> open, closed;
  bool target = false;
  double moved() const { return std::abs(closed - open) / std::abs(open); }
};

std::vector<TruthPole> truth_poles(const Eigen::MatrixXd& g) {
  const auto& ac = truth_model();
  std::vector<TruthPole> out;
  for (const double hz : figure10_options().targets.frequencies_hz)
    out.push_back({nearest_mode(ac, hz).label, nearest_mode(ac, hz).pole, {}, true});
  for (const auto& rb : ac.rigid_poles)
    out.push_back({rb.name, rb.pole, {}, false});
  std::vector<std::complex<double>> start;
  for (const TruthPole& p : out)
    start.push_back(p.open);
  auto tracked = synthesis::track_poles_dense(ac.continuous, g, start, 40);
  EXPECT_TRUE(tracked.ok()) << (tracked.ok() ? "" : tracked.error().message);
  for (std::size_t i = 0; tracked.ok() && i < out.size(); ++i)
    out[i].closed = (*tracked)[i];
  return out;
}

// The stability check of the nominal-model judgement (envelope_on), the part these gates are about.
synthesis::Check nominal_stability(const lti::StateSpace& nominal, const synthesis::GainSet& gains,
                                   const synthesis::SynthesisOptions& o, const std::string& label) {
  synthesis::Verdict v;
  envelope::envelope_on(v, {nominal, {}, {}, label}, gains, o);
  for (const synthesis::Check& c : v.checks) {
    if (c.name == "closed-loop stability on " + label)
      return c;
  }
  return {"closed-loop stability on " + label, false, 0, 0, v.failures()};
}

TEST_P(AircraftFigure10, GainsDesignedOnTheIdentifiedModelDampTheTruth) {
  const auto& ac = truth_model();
  auto gains = figure10_gains(GetParam());
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  const synthesis::SynthesisOptions so = figure10_options();
  const Eigen::MatrixXd g = over_truth_inputs(*gains);
  const std::string label = label_of(GetParam());
  const Eigen::MatrixXd gust = ac.gust_disturbances().Dw;
  std::printf("[%s] ||G|| %.1f, gust feed-through ||G Dw|| %.3g (relative %.2g)\n", label.c_str(),
              gains->G.norm(), (gains->G * gust).norm(),
              (gains->G * gust).norm() / (gains->G.norm() * gust.norm()));
  for (const TruthPole& p : truth_poles(g)) {
    const double zeta = -p.closed.real() / std::abs(p.closed);
    std::printf("[%s] %-34s open %.4f Hz zeta %.4f -> closed %.4f Hz zeta %.4f (moved %.4f)\n",
                label.c_str(), p.name.c_str(), std::abs(p.open) / (2 * M_PI),
                -p.open.real() / std::abs(p.open), std::abs(p.closed) / (2 * M_PI), zeta,
                p.moved());
    if (p.target) {
      EXPECT_GE(zeta, 0.08) << p.name;
    } else {
      EXPECT_LT(p.moved(), 0.02) << "rigid " << p.name;
    }
  }
  std::complex<double> worst;
  const double abscissa = truth_abscissa(g, &worst);
  // A good set also passes the check a flight computer makes against a nominal model.
  const synthesis::Check gate =
      nominal_stability(other_stores_model().continuous, *gains, so, "clean stores");
  std::printf("[%s] truth closed loop: largest real part %.3f at %.2f Hz | %s: %s (%.3f)\n",
              label.c_str(), abscissa, std::abs(worst) / (2 * M_PI), gate.name.c_str(),
              gate.passed ? "passed" : "failed", gate.value);
  EXPECT_LT(abscissa, 0.0) << "closed loop unstable at " << std::abs(worst) / (2 * M_PI) << " Hz";
  EXPECT_TRUE(gate.passed) << gate.detail;
  // The contrast (README): the same design keeping out only the identified model's own rigid
  // modes.
  auto plain = figure10_gains(GetParam(), false);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  const Eigen::MatrixXd gp = over_truth_inputs(*plain);
  const TruthPole* most = nullptr;
  double least_target_zeta = 1.0;
  const std::vector<TruthPole> plain_poles = truth_poles(gp);
  for (const TruthPole& p : plain_poles) {
    if (p.target)
      least_target_zeta = std::min(least_target_zeta, -p.closed.real() / std::abs(p.closed));
    else if (!most || p.moved() > most->moved())
      most = &p;
  }
  ASSERT_NE(most, nullptr);
  const double plain_abscissa = truth_abscissa(gp);
  std::printf(
      "[%s] without the rigid-body output directions: %s moved %.4f, least target zeta %.4f, "
      "truth closed loop largest real part %.3f\n",
      label.c_str(), most->name.c_str(), most->moved(), least_target_zeta, plain_abscissa);
  // Printed, not asserted: without the directions 5 of these 6 flights fail Figure 10 (README);
  // open-loop seed 3 passes (spiral 1.8 %), so no single flight shows the difference.
}

INSTANTIATE_TEST_SUITE_P(Flights, AircraftFigure10, testing::ValuesIn(all_cases()), case_name);

// What the identified model cannot show: the design of open-loop seed 18 destabilises a
// 28-30 Hz mode of the truth (wing 2nd torsion), above the identification band, and so fails
// Figure 10. The nominal model of other stores shows it: the stability check against it fails.
// Over seeds 1-42 that check catches 10 of the 12 such designs and refuses 3 of the 72 others
// (each Figure-10 case prints its truth closed loop and the check; adapt/synthesis/README.md).
TEST(AircraftFigure10Gate, ANominalModelOfOtherStoresCatchesWhatTheIdentifiedModelCannotShow) {
  auto gains = figure10_gains(Case{false, 18});
  ASSERT_TRUE(gains.ok()) << gains.error().message;
  std::complex<double> worst;
  const double truth = truth_abscissa(over_truth_inputs(*gains), &worst);
  std::printf("[open loop seed 18] truth closed loop: largest real part %.3f at %.2f Hz\n", truth,
              std::abs(worst) / (2 * M_PI));
  EXPECT_GT(truth, 0.0) << "this flight's design was expected to destabilise the truth";
  const synthesis::Check gate = nominal_stability(other_stores_model().continuous, *gains,
                                                  figure10_options(), "clean stores");
  std::printf("[open loop seed 18] %s: %s\n", gate.name.c_str(), gate.detail.c_str());
  EXPECT_FALSE(gate.passed);
}
#endif

}  // namespace
}  // namespace midaas::ssid
