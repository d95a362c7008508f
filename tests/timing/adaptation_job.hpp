#pragma once
// The heavy job the timing test runs on core 0 while the loop runs on core 1: the adaptation
// thread's real work, over and over — subspace identification of an 81-sensor record
// (midaas::ssid::identify, N = 5000, m = 4, p = 81) followed by MIDAAS synthesis on the model
// (midaas::synthesis::synthesize). The model is the synthetic aeroelastic model of the
// synthesis tests (5 structural modes, rigid body, 81 sensors); the record is its c2d response
// to white excitation plus sensor noise. Rounds and failures are counted: the test asserts the
// job ran (load was real), not what it found.

#include <pthread.h>
#include <sched.h>

#include <Eigen/Dense>
#include <atomic>
#include <cstdint>
#include <random>
#include <thread>

#include "adapt/lti/discretize.hpp"
#include "adapt/ssid/identify.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "platform/core/blas_threads.hpp"
#include "tests/synthesis/synthetic_models.hpp"

namespace midaas::test {

class AdaptationJob {
 public:
  explicit AdaptationJob(int cpu) {
    // OpenBLAS's own worker threads would otherwise run the job's BLAS calls on core 1 too.
    platform::set_blas_threads(1);
    thread_ = std::thread([this, cpu] { body(cpu); });
  }
  ~AdaptationJob() {
    stop_.store(true);
    thread_.join();
  }
  AdaptationJob(const AdaptationJob&) = delete;
  AdaptationJob& operator=(const AdaptationJob&) = delete;

  std::uint64_t identifications() const { return identifications_.load(); }
  std::uint64_t syntheses() const { return syntheses_.load(); }
  std::uint64_t failures() const { return failures_.load(); }

 private:
  void body(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof(set), &set);

    SyntheticSpec spec;
    spec.sensors = 81;
    const lti::StateSpace plant = make_aeroelastic_model(spec);
    const double ts = 0.004;
    auto discrete = lti::c2d(plant, ts);
    if (!discrete.ok()) {
      failures_.fetch_add(1);
      return;
    }
    const Eigen::Index n_samples = 5000;
    Eigen::MatrixXd u(n_samples, plant.inputs());
    Eigen::MatrixXd y(n_samples, plant.outputs());
    std::mt19937 rng(11);
    std::normal_distribution<double> white(0.0, 1.0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.states());
    for (Eigen::Index k = 0; k < n_samples; ++k) {
      for (Eigen::Index j = 0; j < u.cols(); ++j)
        u(k, j) = 0.01 * white(rng);
      y.row(k) = (discrete->C * x + discrete->D * u.row(k).transpose()).transpose();
      x = discrete->A * x + discrete->B * u.row(k).transpose();
    }
    const double rms = std::sqrt(y.squaredNorm() / static_cast<double>(y.size()));
    for (Eigen::Index i = 0; i < y.size(); ++i)
      y.data()[i] += 0.01 * rms * white(rng);

    ssid::IdentifyOptions id_options;
    id_options.order = plant.states();
    id_options.over_order_factor = 1.0;  // the full order: nothing left to take up by over-order
    const synthesis::SynthesisOptions synth_options;
    while (!stop_.load(std::memory_order_relaxed)) {
      auto id = ssid::identify(ssid::io_of(u, y), ts, id_options);
      identifications_.fetch_add(1);
      if (!id.ok())
        failures_.fetch_add(1);
      if (stop_.load(std::memory_order_relaxed))
        break;
      auto gains = synthesis::synthesize(plant, synth_options);
      syntheses_.fetch_add(1);
      if (!gains.ok())
        failures_.fetch_add(1);
    }
  }

  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> identifications_{0};
  std::atomic<std::uint64_t> syntheses_{0};
  std::atomic<std::uint64_t> failures_{0};
  std::thread thread_;
};

}  // namespace midaas::test
