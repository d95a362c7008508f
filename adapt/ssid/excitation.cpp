#include "adapt/ssid/excitation.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

namespace midaas::ssid {

namespace {

// Marsaglia polar method: the same numbers on every standard library (std::normal_distribution
// is implementation-defined).
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u = 0, v = 0, s = 0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    have_spare_ = true;
    return u * f;
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool have_spare_ = false;
};

// Butterworth low-pass as second-order sections (bilinear transform, prewarped cut-off), run
// in place on one column from zero state.
void butterworth(Eigen::Ref<Eigen::VectorXd> x, double fc, double Ts, int order) {
  const double k = std::tan(M_PI * fc * Ts);
  for (int sec = 0; sec < order / 2; ++sec) {
    const double q = 2.0 * std::sin(M_PI * (2.0 * sec + 1.0) / (2.0 * order));
    const double a0 = 1.0 + q * k + k * k;
    const double b0 = k * k / a0, b1 = 2.0 * b0, b2 = b0;
    const double a1 = 2.0 * (k * k - 1.0) / a0, a2 = (1.0 - q * k + k * k) / a0;
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    for (Eigen::Index t = 0; t < x.size(); ++t) {
      const double y = b0 * x(t) + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x(t);
      y2 = y1;
      y1 = y;
      x(t) = y;
    }
  }
}

// Unit white noise per channel through the low-pass, each column scaled to its RMS target.
Eigen::MatrixXd filtered_noise(const std::vector<double>& rms, double fc, int order,
                               std::uint64_t seed, Eigen::Index samples, double Ts) {
  const auto channels = static_cast<Eigen::Index>(rms.size());
  Eigen::MatrixXd e(samples, channels);
  Normal normal(seed);
  for (Eigen::Index t = 0; t < samples; ++t) {
    for (Eigen::Index c = 0; c < channels; ++c)
      e(t, c) = normal();
  }
  for (Eigen::Index c = 0; c < channels; ++c) {
    butterworth(e.col(c), fc, Ts, order);
    const double now = std::sqrt(e.col(c).squaredNorm() / static_cast<double>(samples));
    e.col(c) *= now > 0.0 ? rms[static_cast<std::size_t>(c)] / now : 0.0;
  }
  return e;
}

}  // namespace

Result<ExcitationDesign> excitation_from_json(const std::string& json_text,
                                              const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    return make_error(where, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    return make_error(where, "expected a JSON object");
  ExcitationDesign d;
  for (const auto& [key, v] : j.items()) {
    if (key == "rms" || key == "low_rms") {
      if (!v.is_array() || v.empty())
        return make_error(where, key + " must be a non-empty array of numbers");
      std::vector<double>& dst = key == "rms" ? d.rms : d.low_rms;
      dst.clear();
      for (const auto& e : v) {
        if (!e.is_number() || e.get<double>() < 0)
          return make_error(where, key + " entries must be numbers >= 0");
        dst.push_back(e.get<double>());
      }
    } else if (key == "bandwidth_hz" || key == "low_bandwidth_hz") {
      if (!v.is_number() || !(v.get<double>() > 0))
        return make_error(where, key + " must be a number > 0");
      (key == "bandwidth_hz" ? d.bandwidth_hz : d.low_bandwidth_hz) = v.get<double>();
    } else if (key == "filter_order") {
      if (!v.is_number_integer())
        return make_error(where, "filter_order must be an even integer 2 .. 8");
      d.filter_order = v.get<int>();
    } else if (key == "seed") {
      if (!v.is_number_unsigned())
        return make_error(where, "seed must be a non-negative integer");
      d.seed = v.get<std::uint64_t>();
    } else {
      return make_error(where, "unknown key '" + key + "'");
    }
  }
  return d;
}

Result<Eigen::MatrixXd> band_limited_excitation(const ExcitationDesign& d, Eigen::Index samples,
                                                double Ts) {
  if (!(Ts > 0.0))
    return make_error("excitation", "sample time must be > 0");
  if (!(d.bandwidth_hz > 0.0) || !(d.bandwidth_hz < 0.5 / Ts)) {
    std::ostringstream os;
    os << "bandwidth_hz " << d.bandwidth_hz << " must lie in (0, Nyquist = " << 0.5 / Ts << ")";
    return make_error("excitation", os.str());
  }
  if (d.filter_order < 2 || d.filter_order > 8 || d.filter_order % 2 != 0)
    return make_error("excitation", "filter_order must be an even integer 2 .. 8");
  if (samples < 2)
    return make_error("excitation", "need at least 2 samples");
  if (!d.low_rms.empty()) {
    if (d.low_rms.size() != d.rms.size())
      return make_error("excitation", "low_rms needs one entry per channel of rms");
    if (!(d.low_bandwidth_hz > 0.0) || !(d.low_bandwidth_hz < 0.5 / Ts))
      return make_error("excitation", "low_bandwidth_hz must lie in (0, Nyquist)");
  }
  for (const auto* v : {&d.rms, &d.low_rms}) {
    for (const double r : *v) {
      if (!(r >= 0.0))
        return make_error("excitation", "rms must be >= 0");
    }
  }
  Eigen::MatrixXd e = filtered_noise(d.rms, d.bandwidth_hz, d.filter_order, d.seed, samples, Ts);
  if (!d.low_rms.empty()) {
    // Its own stream: the broadband component is the same with or without the low band.
    e += filtered_noise(d.low_rms, d.low_bandwidth_hz, d.filter_order,
                        d.seed ^ 0x9e3779b97f4a7c15ULL, samples, Ts);
  }
  return e;
}

}  // namespace midaas::ssid
