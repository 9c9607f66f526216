#include "geometry/radius_profile.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace ct {

namespace {

[[noreturn]] void fail(const std::string& who, const std::string& what) {
  throw std::invalid_argument(who + ": " + what);
}

}  // namespace

RadiusProfile::RadiusProfile(const RadiusSpec& spec, const Curve& curve, const std::string& who)
    : m_kind(spec.kind), m_domain(curve.domain()) {
  const std::size_t want = spec.kind == RadiusSpec::Kind::Constant ? 1
                           : spec.kind == RadiusSpec::Kind::Taper  ? 2
                                                                   : curve.controlParams().size();
  if (spec.values.size() != want) {
    std::ostringstream msg;
    msg << "radius needs " << want
        << (spec.kind == RadiusSpec::Kind::PerPoint ? " values (one per control point)" : " value(s)")
        << ", got " << spec.values.size();
    fail(who, msg.str());
  }
  for (std::size_t i = 0; i < spec.values.size(); ++i) {
    const double r = spec.values[i];
    if (!std::isfinite(r) || r < 0.0) {
      std::ostringstream msg;
      msg << "radius value " << i << " must be a finite number >= 0, got " << r;
      fail(who, msg.str());
    }
  }
  m_min = *std::min_element(spec.values.begin(), spec.values.end());
  m_max = *std::max_element(spec.values.begin(), spec.values.end());
  if (!(m_max > 0.0)) fail(who, "radius is zero everywhere, nothing would be drawn");

  if (spec.kind != RadiusSpec::Kind::PerPoint) {
    m_values.assign(spec.values.begin(), spec.values.end());
    return;
  }
  // Sort the (parameter, value) pairs: interpolation parameters need not be ascending.
  const std::vector<double> params = curve.controlParams();
  std::vector<std::size_t> order(params.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return params[a] < params[b]; });
  m_values.assign(spec.values.begin(), spec.values.end());  // in control-point order, for perPointValues()
  m_params.reserve(order.size());
  std::vector<double> sortedValues;
  sortedValues.reserve(order.size());
  for (std::size_t k : order) {
    m_params.push_back(params[k]);
    sortedValues.push_back(spec.values[k]);
  }
  m_sortedValues = std::move(sortedValues);
}

double RadiusProfile::at(double t) const {
  switch (m_kind) {
    case RadiusSpec::Kind::Constant:
      return m_values[0];
    case RadiusSpec::Kind::Taper: {
      const double len = m_domain.length();
      const double s = len > 0.0 ? (t - m_domain.lo) / len : 0.0;
      return m_values[0] + s * (m_values[1] - m_values[0]);
    }
    case RadiusSpec::Kind::PerPoint: {
      const std::size_t n = m_params.size();
      if (n == 1) return m_sortedValues[0];
      // Piece [k, k+1] containing t; the first / last piece beyond the ends.
      std::size_t k = static_cast<std::size_t>(
          std::upper_bound(m_params.begin(), m_params.end(), t) - m_params.begin());
      k = std::clamp<std::size_t>(k, 1, n - 1) - 1;
      const double a = m_params[k], b = m_params[k + 1];
      if (!(b > a)) return m_sortedValues[k + 1];
      const double s = (t - a) / (b - a);
      return m_sortedValues[k] + s * (m_sortedValues[k + 1] - m_sortedValues[k]);
    }
  }
  return m_values[0];
}

double RadiusProfile::derivative(double t) const {
  switch (m_kind) {
    case RadiusSpec::Kind::Constant:
      return 0.0;
    case RadiusSpec::Kind::Taper: {
      const double len = m_domain.length();
      return len > 0.0 ? (m_values[1] - m_values[0]) / len : 0.0;
    }
    case RadiusSpec::Kind::PerPoint: {
      const std::size_t n = m_params.size();
      if (n == 1) return 0.0;
      std::size_t k = static_cast<std::size_t>(
          std::upper_bound(m_params.begin(), m_params.end(), t) - m_params.begin());
      k = std::clamp<std::size_t>(k, 1, n - 1) - 1;
      const double a = m_params[k], b = m_params[k + 1];
      return b > a ? (m_sortedValues[k + 1] - m_sortedValues[k]) / (b - a) : 0.0;
    }
  }
  return 0.0;
}

}  // namespace ct
