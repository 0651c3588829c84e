#pragma once
/// @file
/// Multi-robot sharing (paper §VII): a server publishes the batches of its own generators
/// (`--share`) and fuses other servers' (`--share-from NS=x,y,z,roll,pitch,yaw`), their
/// positions moved into its own world frame.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/prediction/prediction_service.hpp"

namespace contactfusion::server {

/// "NS" or "NS=x,y,z,roll,pitch,yaw" → the namespace and the pose of its world in ours (m,
/// degrees; rotation about x, then y, then z, fixed axes). @throws std::invalid_argument
/// saying what is wrong.
std::pair<std::string, Eigen::Isometry3d> ParseSharePeer(const std::string& spec);

/// --share: every batch the service fuses from its own generators, published as it is fused.
class BatchSharer : public predictor::BatchRecorder {
 public:
  explicit BatchSharer(dds::Writer<dds::msg::HypothesisBatch>* writer) : writer_(writer) {}
  void OnPlug(const std::string&, const fusion::SourceSettings&, Timestamp) override {}
  void OnBatch(const std::string& source, const fusion::HypothesisBatch& batch) override {
    if (batch.hypotheses.empty() || source.find('/') != std::string::npos) return;  // nothing, or shared with us
    hypotheses_.resize(batch.hypotheses.size());
    for (std::size_t i = 0; i < batch.hypotheses.size(); ++i) {
      const Eigen::Vector3d& p = batch.hypotheses[i].p_W;
      hypotheses_[i] = {{p.x(), p.y(), p.z()}, batch.hypotheses[i].likelihood};
    }
    source_ = source;
    dds::msg::HypothesisBatch m{};
    m.header.stamp = dds::msg::TimeFromNs(batch.stamp.ns());
    m.header.frame_id = dds::View(frame_);
    m.source = dds::View(source_);
    m.type = static_cast<std::uint8_t>(batch.type);
    dds::View(&m.hypotheses, hypotheses_);
    writer_->Write(m);
  }

 private:
  dds::Writer<dds::msg::HypothesisBatch>* writer_;
  std::vector<dds::msg::Hypothesis> hypotheses_;
  std::string source_, frame_;
};

/// Another server whose batches are fused here.
struct SharePeer {
  std::string prefix;  // source names: prefix + generator
  Eigen::Isometry3d X_WP;  // its world in ours
  dds::Reader<dds::msg::HypothesisBatch> reader;
};



}  // namespace contactfusion::server
