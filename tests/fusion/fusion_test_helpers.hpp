#pragma once
// Builders for integrator and condenser tests.

#include <cmath>
#include <initializer_list>

#include "contactfusion/fusion/integrator.hpp"

namespace contactfusion::fusion::test {

inline Timestamp Ms(double ms) { return Timestamp(std::llround(ms * 1e6)); }
inline Duration DMs(double ms) { return Duration(std::llround(ms * 1e6)); }

/// Centre of voxel (i, j, k) on the default 5 mm grid.
inline Eigen::Vector3d Cell(int i, int j, int k) { return Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) * 0.005; }

inline SourceSettings Settings(HypothesisType type, double ttl_ms = 100, double silence_ms = 50,
                               bool single_contact = false, Retention retention = Retention::kReplace) {
  SourceSettings s;
  s.type = type;
  s.ttl = DMs(ttl_ms);
  s.silence_timeout = DMs(silence_ms);
  s.single_contact = single_contact;
  s.retention = retention;
  return s;
}

struct H {
  Eigen::Vector3d p;
  double l;
};

inline HypothesisBatch Batch(SourceId source, double t_ms, HypothesisType type, std::initializer_list<H> hs) {
  HypothesisBatch b;
  b.source = source;
  b.stamp = Ms(t_ms);
  b.type = type;
  for (const H& h : hs) b.hypotheses.push_back({h.p, h.l, std::nullopt});
  return b;
}

inline double LikelihoodAt(const Integrator& integrator, const Eigen::Vector3d& p) {
  const Voxel* v = integrator.space().Find(*integrator.space().grid().KeyOf(p));
  return v == nullptr ? -1.0 : v->Likelihood();  // −1: no voxel stored
}

}  // namespace contactfusion::fusion::test
