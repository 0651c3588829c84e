#pragma once
/// @file
/// The places where the robot touched each mirror object, for scene refinement. A touch is an
/// episode of contacts that a touch sensor (F/T, tactile, finger) felt — range evidence near
/// the hand is not one — and it counts once its episode is over (the intent: refining from the
/// touch still going on would pull the object onto that very contact, and the Support would
/// then confirm it). In practice a touch's first cycles blink at the sensors' thresholds, so
/// most places come from a one-to-three-cycle episode at its start; two whole-touch rules
/// measured worse (predictor/prediction/README.md, "Refinement").

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "contactfusion/fusion/types.hpp"
#include "contactfusion/prediction/contact_attribution.hpp"

namespace contactfusion::predictor {

class TouchEpisodes {
 public:
  /// `touch_sources`: the sources whose evidence in a contact means it was felt.
  explicit TouchEpisodes(std::vector<fusion::SourceId> touch_sources) : touch_sources_(std::move(touch_sources)) {}

  /// One cycle's contacts. While any is felt the episode goes on: each felt contact on an
  /// object with at least half the strongest felt one's total likelihood (a stray voxel of
  /// F/T evidence is not a touch) adds its robot surface point (AttributedContact::surface_W:
  /// the object touched the robot there, so its surface passes through it) under its id, so
  /// two fingers are two places. The first cycle without a felt contact ends it: each id
  /// present in at least half of its cycles becomes a place, the mean of its surface points,
  /// unless a place of that object lies within `distinct` already. Returns whether places
  /// were added.
  /// `accept(object, place)`, when given, vets each new place (e.g. against what the camera
  /// says of the object's pose); a rejected place is dropped.
  bool Observe(const std::vector<AttributedContact>& contacts, double distinct = 0.01,
               const std::function<bool(int, const Eigen::Vector3d&)>& accept = {});

  /// Distinct places per object index.
  const std::map<int, std::vector<Eigen::Vector3d>>& places() const { return places_; }

 private:
  bool Felt(const AttributedContact& a) const;

  struct EpisodeContact {  // a felt contact of the episode going on: the sum of its centroids
    std::uint64_t id;
    int object;
    Eigen::Vector3d sum;
    int cycles;
  };
  std::vector<fusion::SourceId> touch_sources_;
  std::vector<EpisodeContact> episode_;  // cleared (storage kept) when the episode ends
  int episode_cycles_{0};
  std::map<int, std::vector<Eigen::Vector3d>> places_;
};

}  // namespace contactfusion::predictor
