#include "contactfusion/fusion/condenser.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace contactfusion::fusion {
namespace {

using Offset = CondenseScratch::Offset;

// Neighbour offsets (in voxels) within `distance` voxel sizes, excluding the origin.
std::vector<Offset> NeighbourOffsets(double distance) {
  std::vector<Offset> out;
  const int r = static_cast<int>(std::floor(distance));
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y)
      for (int z = -r; z <= r; ++z)
        if ((x || y || z) && x * x + y * y + z * z <= distance * distance + 1e-9) out.push_back({{x, y, z}});
  return out;
}

std::optional<VoxelKey> Shift(VoxelKey key, const Offset& o) {
  for (int i = 0; i < 3; ++i) {
    const int v = int(key.k[i]) + o.d[i];
    if (v < 0 || v > 0xFFFF) return std::nullopt;
    key.k[i] = static_cast<std::uint16_t>(v);
  }
  return key;
}

void AddSources(const Voxel& v, std::vector<SourceId>* sources) {
  for (const Entry& e : v.entries) sources->push_back(e.source);
}

// Fills a contact from its members (indices into scratch.selected, in key order).
Contact MakeContact(const HypothesisSpace& space, const CondenseScratch& s,
                    const std::vector<std::uint32_t>& members) {
  Contact c;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double force_weight = 0.0;
  for (std::uint32_t i : members) {
    const auto& sel = s.selected[i];
    const Eigen::Vector3d x = space.grid().CenterOf(sel.key);
    weighted += sel.likelihood * x;
    c.total_likelihood += sel.likelihood;
    c.peak_likelihood = std::max(c.peak_likelihood, sel.likelihood);
    c.voxels.push_back(sel.key);
    AddSources(*sel.voxel, &c.sources);
    for (const Entry& e : sel.voxel->entries) {
      if (e.type != HypothesisType::kRegular || !e.has_force()) continue;
      force += e.likelihood * e.force();
      force_weight += e.likelihood;
    }
  }
  c.voxel_count = members.size();
  c.centroid_W = weighted / c.total_likelihood;
  double spread = 0.0;
  for (std::uint32_t i : members) {
    const auto& sel = s.selected[i];
    spread += sel.likelihood * (space.grid().CenterOf(sel.key) - c.centroid_W).squaredNorm();
  }
  c.sigma_m = std::sqrt(spread / c.total_likelihood);
  if (force_weight > 0.0) c.f_W = force / force_weight;
  std::sort(c.sources.begin(), c.sources.end());
  c.sources.erase(std::unique(c.sources.begin(), c.sources.end()), c.sources.end());
  return c;
}

bool ContactOrder(const Contact& a, const Contact& b) {
  if (a.total_likelihood != b.total_likelihood) return a.total_likelihood > b.total_likelihood;
  for (int i = 0; i < 3; ++i)
    if (a.centroid_W[i] != b.centroid_W[i]) return a.centroid_W[i] < b.centroid_W[i];
  return false;
}

}  // namespace

std::string_view MethodName(CondenseMethod m) { return m == CondenseMethod::kThreshold ? "threshold" : "cluster"; }

std::optional<CondenseMethod> ParseMethod(std::string_view name) {
  if (name == "threshold") return CondenseMethod::kThreshold;
  if (name == "cluster") return CondenseMethod::kCluster;
  return std::nullopt;
}

ConfigProblems Validate(const CondenserSpec& spec) {
  ConfigProblems problems;
  auto text = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!(spec.t_low > 0.0 && spec.t_low <= 1.0))
    problems.push_back({"t_low", text(spec.t_low), "a likelihood in (0, 1]"});
  if (!(spec.t_high > 0.0 && spec.t_high <= 1.0))
    problems.push_back({"t_high", text(spec.t_high), "a likelihood in (0, 1]"});
  if (!(spec.connect_distance >= 1.0 && spec.connect_distance <= 3.0))
    problems.push_back({"connect_distance", text(spec.connect_distance), "a distance in [1, 3] voxel sizes"});
  return problems;
}

void Condense(const CondenserSpec& spec, const HypothesisSpace& space, CondenseScratch* scratch,
              std::vector<Contact>* contacts) {
  contacts->clear();
  CondenseScratch& s = *scratch;
  s.selected.clear();
  const double threshold = spec.method == CondenseMethod::kThreshold ? spec.t_high : spec.t_low;
  space.ForEachVoxel([&](const Voxel& v) {
    const double h = v.Likelihood();  // 0 unless evidenced; Null voxels are 0
    if (h >= threshold && h > 0.0) s.selected.push_back({v.key, h, &v});
  });
  std::sort(s.selected.begin(), s.selected.end(),
            [](const auto& a, const auto& b) { return a.key < b.key; });

  if (spec.method == CondenseMethod::kThreshold) {
    for (std::uint32_t i = 0; i < s.selected.size(); ++i) {
      s.members.assign(1, i);
      contacts->push_back(MakeContact(space, s, s.members));
    }
    std::sort(contacts->begin(), contacts->end(), ContactOrder);
    return;
  }

  // Flood fill over the selected voxels (the 5 mm voxel flood fill of PITFALLS.md).
  if (s.offsets_for != spec.connect_distance) {
    s.offsets = NeighbourOffsets(spec.connect_distance);
    s.offsets_for = spec.connect_distance;
  }
  s.index.Clear();
  for (std::uint32_t i = 0; i < s.selected.size(); ++i) s.index.Insert(s.selected[i].key.Packed(), i);
  s.label.assign(s.selected.size(), -1);
  int next_label = 0;
  for (std::uint32_t seed = 0; seed < s.selected.size(); ++seed) {
    if (s.label[seed] >= 0) continue;
    s.queue.assign(1, seed);
    s.label[seed] = next_label;
    s.members.clear();
    for (std::size_t head = 0; head < s.queue.size(); ++head) {
      const std::uint32_t cur = s.queue[head];
      s.members.push_back(cur);
      for (const auto& o : s.offsets) {
        const std::optional<VoxelKey> n = Shift(s.selected[cur].key, o);
        if (!n) continue;
        const std::uint32_t* j = s.index.Find(n->Packed());
        if (j == nullptr || s.label[*j] >= 0) continue;
        s.label[*j] = next_label;
        s.queue.push_back(*j);
      }
    }
    // Sum in key order so the result does not depend on the traversal.
    std::sort(s.members.begin(), s.members.end());
    contacts->push_back(MakeContact(space, s, s.members));
    ++next_label;
  }
  std::sort(contacts->begin(), contacts->end(), ContactOrder);
}

}  // namespace contactfusion::fusion
