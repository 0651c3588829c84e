#pragma once
/// @file
/// Export of the hypothesis space: OctoMap `.bt` / `.ot` (the single seam to OctoMap tools
/// and FCL) and PLY point clouds with a likelihood per point.

#include <octomap/OcTree.h>

#include <memory>
#include <string>

#include "contactfusion/fusion/hypothesis_space.hpp"

namespace contactfusion::fusion {

/// An octomap::OcTree of the space at the same resolution (keys coincide):
/// a voxel is occupied iff it is evidenced and H ≥ t_low; Null voxels are free; all others
/// (Support-only, evidenced below t_low) stay unknown. This is what `.bt` stores.
std::unique_ptr<octomap::OcTree> ToOccupancyTree(const HypothesisSpace& space, double t_low);

/// An octomap::OcTree whose node values are the log-odds of H for every evidenced voxel
/// and of H = 0 for Null voxels, clamped to probabilities [0.001, 0.999]. This is what `.ot`
/// stores (OctoMap's full format).
std::unique_ptr<octomap::OcTree> ToLikelihoodTree(const HypothesisSpace& space);

/// Writes `path` as `.bt` (ToOccupancyTree) or `.ot` (ToLikelihoodTree), chosen by extension.
/// @throws LoadError naming the path if the extension is neither or writing fails.
void WriteOctomap(const HypothesisSpace& space, double t_low, const std::string& path);

/// Writes an ASCII PLY of the evidenced voxels' centres with a `likelihood` property (H),
/// in key order. @throws LoadError naming the path if writing fails.
void WritePly(const HypothesisSpace& space, const std::string& path);

}  // namespace contactfusion::fusion
