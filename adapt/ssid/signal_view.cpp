#include "adapt/ssid/signal_view.hpp"

#include <cmath>
#include <sstream>

namespace midaas::ssid {

namespace {

SignalView advance(const SignalView& v, Eigen::Index first, Eigen::Index length) {
  SignalView out = v;
  out.data = v.data + first * v.sample_stride;
  out.samples = length;
  return out;
}

}  // namespace

IoData slice(const IoData& data, Eigen::Index first, Eigen::Index length) {
  IoData out;
  Eigen::Index start = 0;
  for (int i = 0; i < data.count; ++i) {
    const IoSegment& seg = data.pieces[static_cast<std::size_t>(i)];
    const Eigen::Index n = seg.u.samples;
    const Eigen::Index lo = std::max(first, start);
    const Eigen::Index hi = std::min(first + length, start + n);
    if (hi > lo) {
      out.pieces[static_cast<std::size_t>(out.count++)] = {advance(seg.u, lo - start, hi - lo),
                                                           advance(seg.y, lo - start, hi - lo)};
    }
    start += n;
  }
  return out;
}

Status validate(const IoData& data, const std::string& where) {
  if (data.count < 1 || data.count > 2)
    return make_error(where, "no data");
  const Eigen::Index m = data.inputs();
  const Eigen::Index p = data.outputs();
  Eigen::Index offset = 0;
  for (int i = 0; i < data.count; ++i) {
    const IoSegment& seg = data.pieces[static_cast<std::size_t>(i)];
    if (seg.u.samples != seg.y.samples) {
      std::ostringstream os;
      os << "mismatched lengths: u has " << seg.u.samples << " samples, y has " << seg.y.samples;
      return make_error(where, os.str());
    }
    if (seg.u.channels != m || seg.y.channels != p) {
      return make_error(where, "the pieces of the record have different channel counts");
    }
    if ((m > 0 && seg.u.data == nullptr) || (p > 0 && seg.y.data == nullptr)) {
      return make_error(where, "null data pointer");
    }
    for (Eigen::Index t = 0; t < seg.u.samples; ++t) {
      for (Eigen::Index c = 0; c < m; ++c) {
        if (!std::isfinite(seg.u(t, c))) {
          std::ostringstream os;
          os << "u[sample " << offset + t << ", channel " << c << "] is not finite (" << seg.u(t, c)
             << ")";
          return make_error(where, os.str());
        }
      }
      for (Eigen::Index c = 0; c < p; ++c) {
        if (!std::isfinite(seg.y(t, c))) {
          std::ostringstream os;
          os << "y[sample " << offset + t << ", channel " << c << "] is not finite (" << seg.y(t, c)
             << ")";
          return make_error(where, os.str());
        }
      }
    }
    offset += seg.u.samples;
  }
  return {};
}

IoData without_leading_inputs(const IoData& data, Eigen::Index count) {
  IoData out = data;
  for (int i = 0; i < out.count; ++i) {
    SignalView& u = out.pieces[static_cast<std::size_t>(i)].u;
    u.data += count * u.channel_stride;
    u.channels -= count;
  }
  return out;
}

void gather(const IoData& data, Eigen::Index first, Eigen::Index length,
            Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index m = data.inputs();
  Eigen::Index start = 0;
  Eigen::Index col = 0;
  for (int i = 0; i < data.count && col < length; ++i) {
    const IoSegment& seg = data.pieces[static_cast<std::size_t>(i)];
    const Eigen::Index n = seg.u.samples;
    const Eigen::Index lo = std::max(first + col, start);
    const Eigen::Index hi = std::min(first + length, start + n);
    for (Eigen::Index t = lo; t < hi; ++t, ++col) {
      for (Eigen::Index c = 0; c < m; ++c)
        out(c, col) = seg.u(t - start, c);
      for (Eigen::Index c = 0; c < seg.y.channels; ++c)
        out(m + c, col) = seg.y(t - start, c);
    }
    start += n;
  }
}

}  // namespace midaas::ssid
