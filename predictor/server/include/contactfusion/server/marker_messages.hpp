#pragma once
/// @file
/// RViz markers (visualization_msgs/MarkerArray) of the service's latest state: each contact
/// a sphere of radius max(σ, 5 mm) coloured by confidence, with its force as an arrow, and
/// the evidenced voxels at or above the condenser's lower threshold as one CUBE_LIST (RViz is
/// slow beyond some ten thousand cubes, so never the whole space). The first marker deletes
/// the previous set.

#include <string>
#include <vector>

#include "contactfusion/dds/messages.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::server {

class MarkerMessages {
 public:
  explicit MarkerMessages(std::string frame_id);
  /// From `contacts` (the latest cycle's) and the service's hypothesis space, at `stamp`.
  void Fill(const predictor::PredictionService& service, const std::vector<predictor::AttributedContact>& contacts, Timestamp stamp);
  /// Views this object's storage: valid until the next Fill.
  const dds::msg::MarkerArray& markers() const { return array_; }

 private:
  dds::msg::Marker Blank(const char* ns, int id, int type, Timestamp stamp) const;

  std::string frame_id_;
  dds::msg::MarkerArray array_{};
  std::vector<dds::msg::Marker> markers_;
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> points_;  // per marker
  std::vector<geometry_msgs_msg_dds__Point_> cubes_;
  std::vector<std_msgs_msg_dds__ColorRGBA_> cube_colors_;
};

}  // namespace contactfusion::server
