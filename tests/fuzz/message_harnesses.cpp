// The server's input decoders under fuzzing: the bytes are a CDR sample as it arrives from
// the network, turned into a C struct by Cyclone's own deserializer (which checks it, as on
// the receive path), then decoded by the server's readers and handed to a PredictionService,
// exactly what `contactfusion serve` does with a sample. The first byte picks the topic type.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cstdlib>
#include <fstream>
#include <vector>
#include <memory>
#include <string>

#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/server/message_readings.hpp"
#include "fuzz/harnesses.hpp"

namespace contactfusion::fuzz {
namespace {

namespace msg = dds::msg;
using predictor::Reading;

// Cyclone's deserializer for one type: taken from a sample written and read back in-process
// (the sertype a reader would use; Cyclone offers no public call that returns it directly).
struct Decoder {
  const dds_topic_descriptor_t* descriptor{nullptr};
  const ddsi_sertype* type{nullptr};
  std::shared_ptr<void> endpoints;  ///< the writer and reader that keep the type alive
};

template <class T>
Decoder MakeDecoder(dds::Participant& participant, const char* name) {
  const std::string topic = std::string("contactfusion_fuzz_") + name;
  struct Endpoints {
    dds::Writer<T> writer;
    dds::Reader<T> reader;
  };
  auto endpoints = std::make_shared<Endpoints>(Endpoints{dds::Writer<T>(participant, msg::Descriptor<T>(), topic, dds::kReliableQos),
                                                         dds::Reader<T>(participant, msg::Descriptor<T>(), topic, dds::kReliableQos)});
  auto* writer = &endpoints->writer;
  auto* reader = &endpoints->reader;
  T sample{};  // zero: empty strings and sequences
  writer->Write(sample);
  ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  for (int i = 0; i < 2000 && dds_takecdr(reader->get(), &data, 1, &info, DDS_ANY_STATE) != 1; ++i) dds_sleepfor(DDS_MSECS(1));
  if (data == nullptr) {
    std::fprintf(stderr, "fuzz: no sample of %s came back; is DDS working here?\n", name);
    std::abort();
  }
  const ddsi_sertype* type = data->type;
  ddsi_serdata_unref(data);  // the type lives on with the reader
  return {msg::Descriptor<T>(), type, endpoints};
}

struct Setup {
  std::unique_ptr<dds::Participant> participant;
  Decoder joint_state, wrench, tactile, image, pose, pose_array, batch;
  std::unique_ptr<predictor::PredictionService> service;
  server::JointStateReader joints;
  std::unique_ptr<server::TactileReader> tactile_reader;
};

Setup& TheSetup() {
  static Setup* setup = [] {
    // Loopback only, no multicast: the harness must not talk to anyone.
    setenv("CYCLONEDDS_URI",
           "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General>",
           0);
    auto* s = new Setup;
    s->participant = std::make_unique<dds::Participant>(77);
    s->joint_state = MakeDecoder<msg::JointState>(*s->participant, "joint_state");
    s->wrench = MakeDecoder<msg::WrenchStamped>(*s->participant, "wrench");
    s->tactile = MakeDecoder<msg::TactileArray>(*s->participant, "tactile");
    s->image = MakeDecoder<msg::Image>(*s->participant, "image");
    s->pose = MakeDecoder<msg::PoseWithCovarianceStamped>(*s->participant, "pose");
    s->pose_array = MakeDecoder<msg::ObjectPoseArray>(*s->participant, "pose_array");
    s->batch = MakeDecoder<msg::HypothesisBatch>(*s->participant, "batch");
    s->service = std::make_unique<predictor::PredictionService>(
        predictor::LoadServiceSetup(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml"));
    s->tactile_reader = std::make_unique<server::TactileReader>(s->service->mirror().robot().tactile_pads);
    return s;
  }();
  return *setup;
}

// Deserializes `size` bytes as a T; false when Cyclone refuses them (what the network path
// does with a malformed sample: it never reaches the reader).
template <class T>
bool Decode(const Decoder& d, const std::uint8_t* data, std::size_t size, T* sample) {
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<std::uint8_t*>(data);
  iov.iov_len = static_cast<ddsrt_iov_len_t>(size);
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(d.type, SDK_DATA, 1, &iov, size);
  if (sd == nullptr) return false;
  const bool ok = ddsi_serdata_to_sample(sd, sample, nullptr, nullptr);
  ddsi_serdata_unref(sd);
  return ok;
}

// Decodes, reads and delivers one sample of T; the sample's memory is Cyclone's to free.
template <class T, class Read>
void Feed(const Decoder& d, const std::uint8_t* data, std::size_t size, Read read) {
  T sample{};
  if (Decode(d, data, size, &sample)) read(sample);
  dds_sample_free(&sample, d.descriptor, DDS_FREE_CONTENTS);
}

void Deliver(const std::optional<Refusal>& why, const Reading& r) {
  if (!why) (void)predictor::Deliver(r, TheSetup().service.get());
}

}  // namespace

namespace {

// The bytes Cyclone puts on the wire for `sample`, behind the harness's type byte.
template <class T>
void WriteSeed(const std::string& dir, const char* name, std::uint8_t kind, const T& sample) {
  Setup& s = TheSetup();
  const std::string topic = std::string("contactfusion_fuzz_seed_") + name;
  dds::Writer<T> w(*s.participant, msg::Descriptor<T>(), topic, dds::kReliableQos);
  dds::Reader<T> r(*s.participant, msg::Descriptor<T>(), topic, dds::kReliableQos);
  w.Write(sample);
  ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  for (int i = 0; i < 2000 && dds_takecdr(r.get(), &data, 1, &info, DDS_ANY_STATE) != 1; ++i) dds_sleepfor(DDS_MSECS(1));
  if (data == nullptr) return;
  std::vector<std::uint8_t> bytes(ddsi_serdata_size(data) + 1);
  bytes[0] = kind;
  ddsi_serdata_to_ser(data, 0, bytes.size() - 1, bytes.data() + 1);
  ddsi_serdata_unref(data);
  std::ofstream(dir + "/" + name + ".cdr", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

template <class E, class Seq>
void Borrow(std::vector<E>& v, Seq* seq) {
  seq->_maximum = seq->_length = static_cast<std::uint32_t>(v.size());
  seq->_buffer = v.data();
  seq->_release = false;
}

}  // namespace

void WriteServerMessageSeeds(const std::string& dir) {
  char world[] = "world", camera[] = "head_camera", box[] = "box", range[] = "range", pad1[] = "pad1";
  char j2[] = "joint2", j4[] = "joint4", j6[] = "joint6", j7[] = "joint7", enc[] = "16UC1";
  const msg::Header header{{12, 500000000}, world};

  msg::JointState joints{};
  joints.header = header;
  std::vector<char*> names = {j2, j4, j6, j7};
  std::vector<double> positions = {0.75, 1.45, 0.4, 0.6};
  Borrow(names, &joints.name);
  Borrow(positions, &joints.position);
  WriteSeed(dir, "joint_state", 0, joints);

  msg::WrenchStamped wrench{};
  wrench.header = header;
  wrench.wrench.force = {1.5, -0.2, 3.0};
  wrench.wrench.torque = {0.01, 0.02, -0.03};
  WriteSeed(dir, "wrench", 1, wrench);

  msg::TactileArray tactile{};
  tactile.header = header;
  std::vector<double> taxels(84, 0.0);
  taxels[40] = 0.6;
  std::vector<msg::TactilePad> pads(1);
  pads[0].name = pad1;
  Borrow(taxels, &pads[0].values);
  Borrow(pads, &tactile.pads);
  WriteSeed(dir, "tactile", 2, tactile);

  msg::Image image{};
  image.header = {{12, 500000000}, camera};
  image.height = 240;
  image.width = 320;
  image.encoding = enc;
  image.step = 640;
  std::vector<std::uint8_t> pixels(320 * 240 * 2);
  for (std::size_t i = 0; i < pixels.size(); i += 2) pixels[i] = 0xe8, pixels[i + 1] = 0x03;  // 1000 mm
  Borrow(pixels, &image.data);
  WriteSeed(dir, "image", 3, image);

  msg::PoseWithCovarianceStamped pose{};
  pose.header = header;
  pose.pose.pose.position = {0.6, -0.1, 0.75};
  pose.pose.pose.orientation = {0, 0, 0, 1};
  for (int i = 0; i < 6; ++i) pose.pose.covariance[7 * i] = 1e-4;
  WriteSeed(dir, "object_pose", 4, pose);

  msg::ObjectPoseArray poses{};
  poses.header = header;
  std::vector<msg::ObjectPose> objects(1);
  objects[0].name = box;
  objects[0].pose = pose.pose;
  Borrow(objects, &poses.objects);
  WriteSeed(dir, "object_poses", 5, poses);

  msg::HypothesisBatch batch{};
  batch.header = header;
  batch.source = range;
  batch.type = 0;
  std::vector<msg::Hypothesis> hypotheses = {{{0.6, 0.1, 0.8}, 0.7}, {{0.61, 0.1, 0.8}, 0.5}, {{0.6, 0.11, 0.8}, 0.2}};
  Borrow(hypotheses, &batch.hypotheses);
  WriteSeed(dir, "hypothesis_batch", 6, batch);
}

int ServerMessages(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  Setup& s = TheSetup();
  const std::uint8_t* cdr = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 7) {
    case 0:
      Feed<msg::JointState>(s.joint_state, cdr, n, [&](const msg::JointState& m) {
        Reading r;
        Deliver(s.joints.Read(m, &r), r);
      });
      break;
    case 1:
      Feed<msg::WrenchStamped>(s.wrench, cdr, n, [&](const msg::WrenchStamped& m) {
        Reading r;
        Deliver(server::ReadWrench(m, &r), r);
      });
      break;
    case 2:
      Feed<msg::TactileArray>(s.tactile, cdr, n, [&](const msg::TactileArray& m) {
        Reading r;
        Deliver(s.tactile_reader->Read(m, &r), r);
      });
      break;
    case 3:
      Feed<msg::Image>(s.image, cdr, n, [&](const msg::Image& m) {
        Reading r;
        Deliver(server::ReadDepthImage(m, *s.service->mirror().robot().depth_camera, &r), r);
      });
      break;
    case 4:
      Feed<msg::PoseWithCovarianceStamped>(s.pose, cdr, n, [&](const msg::PoseWithCovarianceStamped& m) {
        Reading r;
        std::string line;
        Deliver(server::ReadObjectPose("box", m.header, m.pose, &r, &line), r);
      });
      break;
    case 5:
      Feed<msg::ObjectPoseArray>(s.pose_array, cdr, n, [&](const msg::ObjectPoseArray& m) {
        for (std::uint32_t i = 0; i < m.objects._length; ++i) {
          Reading r;
          std::string line;
          Deliver(server::ReadObjectPose(dds::Text(m.objects._buffer[i].name), m.header, m.objects._buffer[i].pose, &r, &line), r);
        }
      });
      break;
    default:
      Feed<msg::HypothesisBatch>(s.batch, cdr, n, [&](const msg::HypothesisBatch& m) {
        Reading r;
        Deliver(server::ReadSharedBatch(m, "peer/", Eigen::Isometry3d::Identity(), &r), r);
      });
      break;
  }
  return 0;
}

}  // namespace contactfusion::fuzz
