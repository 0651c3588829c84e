#include "contactfusion/fusion/condenser.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contactfusion/common/keep_storage.hpp"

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
// Voxels below `floor` count in the totals but do not move the centroid or σ.
void FillContact(const HypothesisSpace& space, const CondenseScratch& s, const std::vector<std::uint32_t>& members,
                 double floor, Contact* out) {
  // Start from a default contact but keep the vectors' storage, so a steady cycle does not allocate.
  std::vector<VoxelKey> voxels = std::move(out->voxels);
  std::vector<SourceId> sources = std::move(out->sources);
  *out = Contact{};
  out->voxels = std::move(voxels);
  out->sources = std::move(sources);
  out->voxels.clear();
  out->sources.clear();
  Contact& c = *out;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double force_weight = 0.0;
  for (std::uint32_t i : members) c.peak_likelihood = std::max(c.peak_likelihood, s.selected[i].likelihood);
  double centroid_weight = 0.0;
  for (std::uint32_t i : members) {
    const auto& sel = s.selected[i];
    const Eigen::Vector3d x = space.grid().CenterOf(sel.key);
    if (sel.likelihood >= floor) {
      weighted += sel.likelihood * x;
      centroid_weight += sel.likelihood;
    }
    c.total_likelihood += sel.likelihood;
    c.voxels.push_back(sel.key);
    AddSources(*sel.voxel, &c.sources);
    for (const Entry& e : sel.voxel->entries) {
      if (e.type != HypothesisType::kRegular || !e.has_force()) continue;
      force += e.likelihood * e.force();
      force_weight += e.likelihood;
    }
  }
  c.voxel_count = members.size();
  c.centroid_W = weighted / centroid_weight;
  double spread = 0.0;
  for (std::uint32_t i : members) {
    const auto& sel = s.selected[i];
    if (sel.likelihood >= floor) spread += sel.likelihood * (space.grid().CenterOf(sel.key) - c.centroid_W).squaredNorm();
  }
  c.sigma_m = std::sqrt(spread / centroid_weight);
  if (force_weight > 0.0) c.f_W = force / force_weight;
  std::sort(c.sources.begin(), c.sources.end());
  c.sources.erase(std::unique(c.sources.begin(), c.sources.end()), c.sources.end());
}

// The next contact slot of `contacts`: an existing or spare one (its storage reused) or a new one.
Contact* NextContact(std::vector<Contact>* contacts, std::size_t* used, std::vector<Contact>* spare) {
  if (*used == contacts->size()) common::ResizeKeepingStorage(contacts, *used + 1, spare);
  return &(*contacts)[(*used)++];
}

bool ContactOrder(const Contact& a, const Contact& b) {
  if (a.total_likelihood != b.total_likelihood) return a.total_likelihood > b.total_likelihood;
  for (int i = 0; i < 3; ++i)
    if (a.centroid_W[i] != b.centroid_W[i]) return a.centroid_W[i] < b.centroid_W[i];
  return false;
}

}  // namespace

ConfigProblems Validate(const CondenserSpec& spec) {
  ConfigProblems problems;
  if (!(spec.t_low > 0.0 && spec.t_low <= 1.0))
    problems.push_back({"t_low", ValueText(spec.t_low), "a likelihood in (0, 1]"});
  if (!(spec.t_high > 0.0 && spec.t_high <= 1.0))
    problems.push_back({"t_high", ValueText(spec.t_high), "a likelihood in (0, 1]"});
  if (!(spec.connect_distance >= 1.0 && spec.connect_distance <= 3.0))
    problems.push_back({"connect_distance", ValueText(spec.connect_distance), "a distance in [1, 3] voxel sizes"});
  if (!(spec.peak_fraction >= 0.0 && spec.peak_fraction < 1.0))
    problems.push_back({"peak_fraction", ValueText(spec.peak_fraction), "a fraction in [0, 1)"});
  return problems;
}

namespace {

std::uint32_t FindRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void Union(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = FindRoot(parent, a);
  b = FindRoot(parent, b);
  if (a == b) return;
  if (b < a) std::swap(a, b);
  parent[b] = a;  // the smaller index (first in key order) stays root
}

// label[i] = the index of i's union-find set, numbered in key order of the sets' roots.
int LabelRoots(CondenseScratch* scratch) {
  CondenseScratch& s = *scratch;
  const auto n = static_cast<std::uint32_t>(s.selected.size());
  s.label.assign(n, -1);
  int sets = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t root = FindRoot(s.parent, i);
    if (s.label[root] < 0) s.label[root] = sets++;
    s.label[i] = s.label[root];
  }
  return sets;
}

// Splits each cluster at its valleys: the cluster's core (voxels with H ≥ its floor) falls
// into connected parts, one contact each; every other voxel joins the part that reaches it
// first, walking outwards breadth-first over the neighbourhood (ties: key order). Two fingers
// on one object, whose evidence the object's surface between them joins into one cluster,
// stay two contacts instead of one centroid between them. Returns the number of parts;
// label[i] is i's part.
int SplitAtValleys(CondenseScratch* scratch) {
  CondenseScratch& s = *scratch;
  const auto n = static_cast<std::uint32_t>(s.selected.size());
  auto core = [&](std::uint32_t i) { return s.selected[i].likelihood >= s.floor[i]; };
  s.cluster.assign(s.label.begin(), s.label.end());
  for (std::uint32_t i = 0; i < n; ++i) s.parent[i] = i;
  for (const auto& [a, b] : s.edges)
    if (core(a) && core(b)) Union(s.parent, a, b);
  // Parts numbered by their cores' roots; the rest unlabelled until reached. A cluster whose
  // core is in one piece is one part, with no walk (most clusters).
  s.label.assign(n, -1);
  s.cluster_part.assign(s.peak.size(), -1);  // its part; -2: several
  int parts = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!core(i)) continue;
    const std::uint32_t root = FindRoot(s.parent, i);
    if (s.label[root] < 0) {
      s.label[root] = parts++;
      int& part = s.cluster_part[static_cast<std::size_t>(s.cluster[i])];
      part = part == -1 ? s.label[root] : -2;
    }
    s.label[i] = s.label[root];
  }
  auto several = [&](std::uint32_t i) { return s.cluster_part[static_cast<std::size_t>(s.cluster[i])] == -2; };
  for (std::uint32_t i = 0; i < n; ++i)
    if (s.label[i] < 0 && !several(i)) s.label[i] = s.cluster_part[static_cast<std::size_t>(s.cluster[i])];
  // The rest: breadth-first from every core of those clusters at once (a FIFO queue seeded
  // in key order), over their neighbour lists in compressed rows.
  s.adjacency_start.assign(n + 1, 0);
  for (const auto& [a, b] : s.edges)
    if (several(a)) {
      ++s.adjacency_start[a + 1];
      ++s.adjacency_start[b + 1];
    }
  for (std::uint32_t i = 0; i < n; ++i) s.adjacency_start[i + 1] += s.adjacency_start[i];
  s.adjacency.resize(s.adjacency_start[n]);
  s.cursor.assign(s.adjacency_start.begin(), s.adjacency_start.end() - 1);
  for (const auto& [a, b] : s.edges)
    if (several(a)) {
      s.adjacency[s.cursor[a]++] = b;
      s.adjacency[s.cursor[b]++] = a;
    }
  s.queue.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (core(i) && several(i)) s.queue.push_back(i);
  for (std::size_t head = 0; head < s.queue.size(); ++head) {
    const std::uint32_t i = s.queue[head];
    for (std::uint32_t k = s.adjacency_start[i]; k < s.adjacency_start[i + 1]; ++k) {
      const std::uint32_t j = s.adjacency[k];
      if (s.label[j] >= 0) continue;
      s.label[j] = s.label[i];
      s.queue.push_back(j);
    }
  }
  return parts;
}

}  // namespace

void Condense(const CondenserSpec& spec, const HypothesisSpace& space, CondenseScratch* scratch,
              std::vector<Contact>* contacts) {
  std::size_t used = 0;  // contacts' elements are reused, and the surplus dropped at the end
  CondenseScratch& s = *scratch;
  s.selected.clear();
  const double threshold = spec.method == CondenseMethod::kThreshold ? spec.t_high : spec.t_low;
  space.ForEachVoxel([&](const Voxel& v) {
    const double h = v.Likelihood();  // 0 unless evidenced; Null voxels are 0
    if (h >= threshold && h > 0.0) s.selected.push_back({v.key, h, &v});
  });
  std::sort(s.selected.begin(), s.selected.end(),
            [](const auto& a, const auto& b) { return a.key.Packed() < b.key.Packed(); });
  const auto n = static_cast<std::uint32_t>(s.selected.size());

  if (spec.method == CondenseMethod::kThreshold) {
    for (std::uint32_t i = 0; i < n; ++i) {
      s.members.assign(1, i);
      FillContact(space, s, s.members, 0.0, NextContact(contacts, &used, &s.spare));
    }
    common::ResizeKeepingStorage(contacts, used, &s.spare);
    std::sort(contacts->begin(), contacts->end(), ContactOrder);
    return;
  }

  // Euclidean clustering (the paper's PCL step) as union-find over voxel neighbours: each
  // voxel looks only at the "forward" half of its neighbourhood, in a dense local grid when
  // the selection's bounding box is small, else in a hash index.
  if (s.offsets_for != spec.connect_distance) {
    s.offsets.clear();
    for (const Offset& o : NeighbourOffsets(spec.connect_distance))
      if (o.d[0] > 0 || (o.d[0] == 0 && (o.d[1] > 0 || (o.d[1] == 0 && o.d[2] > 0)))) s.offsets.push_back(o);
    s.offsets_for = spec.connect_distance;
  }
  s.parent.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) s.parent[i] = i;
  s.edges.clear();
  if (spec.split) s.edges.reserve(s.offsets.size() * n);  // at most this many: grows once, not in steps
  auto connect = [&](std::uint32_t i, std::uint32_t j) {
    Union(s.parent, i, j);
    if (spec.split) s.edges.emplace_back(i, j);  // the split walks the same neighbourhood again
  };
  if (n > 0) {
    int lo[3] = {65535, 65535, 65535}, hi[3] = {0, 0, 0};
    for (const auto& sel : s.selected)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min<int>(lo[a], sel.key.k[a]);
        hi[a] = std::max<int>(hi[a], sel.key.k[a]);
      }
    const std::int64_t dims[3] = {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
    const std::int64_t volume = dims[0] * dims[1] * dims[2];
    if (volume <= std::max<std::int64_t>(1 << 20, 16 * std::int64_t{n})) {
      if (s.grid.size() < static_cast<std::size_t>(volume)) s.grid.assign(static_cast<std::size_t>(volume), 0);
      auto cell = [&](int x, int y, int z) { return (std::int64_t{x - lo[0]} * dims[1] + (y - lo[1])) * dims[2] + (z - lo[2]); };
      for (std::uint32_t i = 0; i < n; ++i) {
        const auto& k = s.selected[i].key.k;
        s.grid[static_cast<std::size_t>(cell(k[0], k[1], k[2]))] = i + 1;
      }
      for (std::uint32_t i = 0; i < n; ++i) {
        const auto& k = s.selected[i].key.k;
        for (const Offset& o : s.offsets) {
          const int x = k[0] + o.d[0], y = k[1] + o.d[1], z = k[2] + o.d[2];
          if (x > hi[0] || y < lo[1] || y > hi[1] || z < lo[2] || z > hi[2]) continue;
          const std::uint32_t j = s.grid[static_cast<std::size_t>(cell(x, y, z))];
          if (j != 0) connect(i, j - 1);
        }
      }
      for (const auto& sel : s.selected) s.grid[static_cast<std::size_t>(cell(sel.key.k[0], sel.key.k[1], sel.key.k[2]))] = 0;
    } else {
      s.index.Clear();
      for (std::uint32_t i = 0; i < n; ++i) s.index.Insert(s.selected[i].key.Packed(), i);
      for (std::uint32_t i = 0; i < n; ++i)
        for (const Offset& o : s.offsets) {
          const std::optional<VoxelKey> nb = Shift(s.selected[i].key, o);
          if (!nb) continue;
          if (const std::uint32_t* j = s.index.Find(nb->Packed())) connect(i, *j);
        }
    }
  }

  int clusters = LabelRoots(&s);
  s.peak.assign(static_cast<std::size_t>(clusters), 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    double& peak = s.peak[static_cast<std::size_t>(s.label[i])];
    peak = std::max(peak, s.selected[i].likelihood);
  }
  s.floor.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) s.floor[i] = spec.peak_fraction * s.peak[static_cast<std::size_t>(s.label[i])];
  if (spec.split) clusters = SplitAtValleys(&s);
  // Members of each contact in key order (the selection is sorted), so sums do not depend
  // on any traversal order.
  s.cluster_start.assign(static_cast<std::size_t>(clusters) + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++s.cluster_start[static_cast<std::size_t>(s.label[i]) + 1];
  for (int c = 0; c < clusters; ++c) s.cluster_start[c + 1] += s.cluster_start[c];
  s.queue.assign(s.cluster_start.begin(), s.cluster_start.end() - 1);  // fill cursor per cluster
  s.ordered.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) s.ordered[s.queue[static_cast<std::size_t>(s.label[i])]++] = i;
  for (int c = 0; c < clusters; ++c) {
    s.members.assign(s.ordered.begin() + s.cluster_start[c], s.ordered.begin() + s.cluster_start[c + 1]);
    FillContact(space, s, s.members, s.floor[s.members.front()], NextContact(contacts, &used, &s.spare));
  }
  common::ResizeKeepingStorage(contacts, used, &s.spare);
  std::sort(contacts->begin(), contacts->end(), ContactOrder);
}

}  // namespace contactfusion::fusion
