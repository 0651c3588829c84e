#pragma once
/// @file
/// A fusion cycle's output as the server's messages: contacts (contactfusion_msgs/ContactArray),
/// surprises, and refined object poses. The messages view storage kept here and reused from
/// cycle to cycle, so steady state publishes without building strings.

#include <deque>
#include <string>
#include <vector>

#include "contactfusion/dds/messages.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::server {

class CycleMessages {
 public:
  /// `frame_id`: the world frame's name in the headers.
  explicit CycleMessages(std::string frame_id);

  /// Fills the three messages from `cycle`. They view this object's storage and `service`'s
  /// names: valid until the next Fill, while `service` lives.
  void Fill(const predictor::PredictionService& service, const predictor::CycleOutput& cycle);
  const dds::msg::ContactArray& contacts() const { return contacts_; }
  const dds::msg::SurpriseArray& surprises() const { return surprises_; }
  const dds::msg::ObjectPoseArray& refined() const { return refined_; }

 private:
  const char* SourceName(const predictor::PredictionService& service, fusion::SourceId id);

  std::string frame_id_;
  // By source id, filled on first use. A deque: growing it keeps the names already handed out
  // where they are (a vector moved them, and a message still pointing at a moved short string
  // was read after free — AddressSanitizer, a grasp over DDS).
  std::deque<std::string> source_names_;
  dds::msg::ContactArray contacts_{};
  std::vector<dds::msg::Contact> contact_storage_;
  std::vector<std::vector<char*>> contact_sources_;
  std::vector<dds::msg::ContactEvent> events_;
  dds::msg::SurpriseArray surprises_{};
  std::vector<dds::msg::Surprise> surprise_storage_;
  dds::msg::ObjectPoseArray refined_{};
  std::vector<dds::msg::ObjectPose> refined_storage_;
};

/// geometry_msgs/PoseWithCovariance of an estimate (covariance row-major, position then rotation).
geometry_msgs_msg_dds__PoseWithCovariance_ PoseMessage(const scene::PoseEstimate& estimate);

}  // namespace contactfusion::server
