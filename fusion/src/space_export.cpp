#include "contactfusion/fusion/space_export.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <vector>

#include "contactfusion/common/error.hpp"

namespace contactfusion::fusion {
namespace {

constexpr double kMinProbability = 0.001;
constexpr double kMaxProbability = 0.999;

std::unique_ptr<octomap::OcTree> EmptyTree(const HypothesisSpace& space) {
  auto tree = std::make_unique<octomap::OcTree>(space.spec().voxel_size);
  tree->setClampingThresMin(kMinProbability);
  tree->setClampingThresMax(kMaxProbability);
  return tree;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::unique_ptr<octomap::OcTree> ToOccupancyTree(const HypothesisSpace& space, double t_low) {
  auto tree = EmptyTree(space);
  std::vector<VoxelKey> keys;
  space.SortedKeys(&keys);
  for (const VoxelKey& key : keys) {
    const Voxel& v = *space.Find(key);
    if (v.HasNull()) {
      tree->updateNode(key.ToOcTreeKey(), false, /*lazy_eval=*/true);
    } else if (v.IsEvidenced() && v.Likelihood() >= t_low) {
      tree->updateNode(key.ToOcTreeKey(), true, /*lazy_eval=*/true);
    }
  }
  tree->updateInnerOccupancy();
  return tree;
}

std::unique_ptr<octomap::OcTree> ToLikelihoodTree(const HypothesisSpace& space) {
  auto tree = EmptyTree(space);
  std::vector<VoxelKey> keys;
  space.SortedKeys(&keys);
  for (const VoxelKey& key : keys) {
    const Voxel& v = *space.Find(key);
    if (!v.HasNull() && !v.IsEvidenced()) continue;  // Support-only: invisible to export
    const double h = std::clamp(v.Likelihood(), kMinProbability, kMaxProbability);
    tree->setNodeValue(key.ToOcTreeKey(), static_cast<float>(std::log(h / (1.0 - h))), /*lazy_eval=*/true);
  }
  tree->updateInnerOccupancy();
  return tree;
}

void WriteOctomap(const HypothesisSpace& space, double t_low, const std::string& path) {
  bool ok = false;
  if (EndsWith(path, ".bt")) {
    ok = ToOccupancyTree(space, t_low)->writeBinary(path);
  } else if (EndsWith(path, ".ot")) {
    ok = ToLikelihoodTree(space)->write(path);
  } else {
    CF_THROW_UNLESS(false, path, ": expected a file name ending in .bt (occupancy) or .ot (likelihood)");
  }
  CF_THROW_UNLESS(ok, path, ": could not write the OctoMap file");
}

void WritePly(const HypothesisSpace& space, const std::string& path) {
  std::vector<VoxelKey> keys;
  space.SortedKeys(&keys);
  std::vector<VoxelKey> evidenced;
  for (const VoxelKey& k : keys)
    if (space.Find(k)->IsEvidenced() && !space.Find(k)->HasNull()) evidenced.push_back(k);
  std::ofstream out(path);
  CF_THROW_UNLESS(out.good(), path, ": could not open for writing");
  out << "ply\nformat ascii 1.0\ncomment contactfusion hypothesis space, voxel size "
      << space.spec().voxel_size << " m\nelement vertex " << evidenced.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty double likelihood\nend_header\n";
  out << std::setprecision(17);
  for (const VoxelKey& k : evidenced) {
    const Eigen::Vector3d c = space.grid().CenterOf(k);
    out << c.x() << ' ' << c.y() << ' ' << c.z() << ' ' << space.Find(k)->Likelihood() << '\n';
  }
  CF_THROW_UNLESS(out.good(), path, ": write failed");
}

}  // namespace contactfusion::fusion
