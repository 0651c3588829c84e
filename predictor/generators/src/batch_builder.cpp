#include "contactfusion/generators/batch_builder.hpp"

#include <algorithm>
#include <cmath>

namespace contactfusion::generators {

void BatchBuilder::Clear() {
  index_.Clear();
  cells_.clear();
}

void BatchBuilder::Add(const Eigen::Vector3d& p_W, double weight, const std::optional<Eigen::Vector3d>& f_W) {
  if (!std::isfinite(weight) || weight <= 0) return;
  const auto key = grid_.KeyOf(p_W);
  if (!key) return;
  auto [index, inserted] = index_.Insert(key->Packed(), static_cast<std::uint32_t>(cells_.size()));
  if (inserted) cells_.push_back(Cell{*key});
  Cell& c = cells_[*index];
  c.sum += weight;
  c.max = std::max(c.max, weight);
  if (f_W && f_W->allFinite()) {
    c.f_sum += weight * *f_W;
    c.f_weight += weight;
  }
}

void BatchBuilder::Build(bool single_contact, double drop, std::vector<fusion::Hypothesis>* out) const {
  out->clear();
  double total = 0;
  for (const Cell& c : cells_) total += c.sum;
  sorted_.clear();
  for (const Cell& c : cells_) sorted_.push_back(&c);
  std::sort(sorted_.begin(), sorted_.end(), [](const Cell* a, const Cell* b) { return a->key < b->key; });
  for (const Cell* c : sorted_) {
    const double p = single_contact ? (total > 0 ? c->sum / total : 0.0) : std::min(1.0, c->max);
    if (!single_contact && p <= drop) continue;
    fusion::Hypothesis h;
    h.p_W = grid_.CenterOf(c->key);
    h.likelihood = p;
    if (c->f_weight > 0) h.f_W = Eigen::Vector3d(c->f_sum / c->f_weight);
    out->push_back(h);
  }
}

}  // namespace contactfusion::generators
