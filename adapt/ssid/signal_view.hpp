#pragma once
// Read-only views of input/output records that live anywhere: an Eigen matrix (N x channels,
// column-major), a sample-major array (a ring of preallocated samples), or two pieces of a ring
// that wrapped. Identification reads the data through these views and never copies the window.

#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <string>

#include "platform/core/result.hpp"

namespace midaas::ssid {

// Element (t, c) of a signal is data[t * sample_stride + c * channel_stride].
struct SignalView {
  const double* data = nullptr;
  Eigen::Index samples = 0;
  Eigen::Index channels = 0;
  Eigen::Index sample_stride = 1;
  Eigen::Index channel_stride = 0;

  double operator()(Eigen::Index t, Eigen::Index c) const {
    return data[t * sample_stride + c * channel_stride];
  }
};

// An N x channels Eigen matrix (column-major: one column per channel).
inline SignalView view_of(const Eigen::MatrixXd& m) {
  return SignalView{m.data(), m.rows(), m.cols(), 1, m.rows()};
}

// A sample-major array: the channels of one sample are contiguous (the layout of a telemetry
// ring of preallocated samples). `stride` is the distance between samples (>= channels).
inline SignalView sample_major(const double* data, Eigen::Index samples, Eigen::Index channels,
                               Eigen::Index stride) {
  return SignalView{data, samples, channels, stride, 1};
}

// One stretch of input/output record: u and y cover the same samples.
struct IoSegment {
  SignalView u;
  SignalView y;
};

// A record made of up to two consecutive segments (a ring window that wraps: the older piece
// first). Samples are numbered 0 .. samples()-1 across the pieces.
struct IoData {
  std::array<IoSegment, 2> pieces{};
  int count = 0;

  static IoData single(SignalView u, SignalView y) {
    IoData d;
    d.pieces[0] = {u, y};
    d.count = 1;
    return d;
  }
  static IoData wrapped(IoSegment older, IoSegment newer) {
    IoData d;
    d.pieces = {older, newer};
    d.count = 2;
    return d;
  }

  Eigen::Index samples() const {
    Eigen::Index n = 0;
    for (int i = 0; i < count; ++i)
      n += pieces[static_cast<std::size_t>(i)].u.samples;
    return n;
  }
  Eigen::Index inputs() const { return count > 0 ? pieces[0].u.channels : 0; }
  Eigen::Index outputs() const { return count > 0 ? pieces[0].y.channels : 0; }
};

// An N x m input matrix and an N x p output matrix.
inline IoData io_of(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  return IoData::single(view_of(u), view_of(y));
}

// The sub-record [first, first + length) of `data` (used to split estimation and validation).
// The range must lie inside the record.
IoData slice(const IoData& data, Eigen::Index first, Eigen::Index length);

// The same record without its first `count` input channels (excitation used as instruments).
IoData without_leading_inputs(const IoData& data, Eigen::Index count);

// Checks that every piece has matching u/y lengths, consistent channel counts and only finite
// values. `where` prefixes the message, which names the signal, sample and channel.
Status validate(const IoData& data, const std::string& where);

// Copies samples [first, first + length) into `out` (columns = samples, rows = [u; y]), the
// layout the correlation and least-squares passes multiply with BLAS-3.
void gather(const IoData& data, Eigen::Index first, Eigen::Index length,
            Eigen::Ref<Eigen::MatrixXd> out);

}  // namespace midaas::ssid
