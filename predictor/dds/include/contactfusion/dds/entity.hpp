#pragma once
/// @file
/// Cyclone DDS's C API behind small RAII types: a participant, typed writers and readers with
/// ROS 2's QoS profiles, and one error type naming what failed. Debian packages no C++
/// binding for Cyclone, so this is the whole C++ face of DDS in the project.

#include <dds/dds.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace contactfusion::dds {

/// A DDS call failed; what() names the call, the topic and Cyclone's reason.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `result` when it is a valid entity or return code; throws DdsError naming `what` otherwise.
dds_entity_t Check(dds_entity_t result, const std::string& what);

/// Owns one DDS entity (deleted with its children on destruction). Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      Reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { Reset(); }
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }

 private:
  void Reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }
  dds_entity_t e_{0};
};

/// ROS 2's QoS profiles (rmw's defaults): sensor data is best-effort keep-last 5; the default
/// profile, and services, reliable keep-last 10. Both volatile.
struct Qos {
  bool reliable{true};
  int depth{10};
};
inline constexpr Qos kSensorQos{false, 5};
/// What the server reads sensors with: best effort as ROS 2 sensors publish (history is not
/// matched between ends), but 100 deep, so a slow cycle (a depth image) loses no reading.
inline constexpr Qos kSensorInputQos{false, 100};
/// What the server writes cycles with and the client reads them with: reliable as ROS 2's
/// default profile, but deep enough for a burst of cycles after a slow moment (keep-last 10
/// would overwrite cycles not yet acknowledged; depth is not matched either).
inline constexpr Qos kCyclesQos{true, 200};
inline constexpr Qos kReliableQos{true, 10};

/// One domain participant. `domain` < 0: Cyclone's default (CYCLONEDDS_URI, else domain 0).
class Participant {
 public:
  /// `security_dir`: a folder of DDS Security files (security.hpp); empty: no security.
  explicit Participant(int domain = -1, const std::string& security_dir = {});
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

namespace detail {
/// A topic of `type` named `name` (the DDS name, e.g. "rt/robot/joint_states").
Entity CreateTopic(const Participant& p, const dds_topic_descriptor_t* type, const std::string& name);
/// Reader/writer QoS: the profile, classic CDR (XCDR1; ROS 2 offers nothing else).
dds_qos_t* CreateQos(Qos qos);
}  // namespace detail

/// Writes samples of the idlc-generated C type T.
template <class T>
class Writer {
 public:
  Writer(const Participant& p, const dds_topic_descriptor_t* type, std::string name, Qos qos) : name_(std::move(name)) {
    topic_ = detail::CreateTopic(p, type, name_);
    dds_qos_t* q = detail::CreateQos(qos);
    writer_ = Entity(dds_create_writer(p.get(), topic_.get(), q, nullptr));
    dds_delete_qos(q);
    Check(writer_.get(), "create writer on '" + name_ + "'");
  }
  /// Publishes `sample`; false (and nothing thrown) when DDS refuses it, e.g. out of resources.
  bool Write(const T& sample) { return dds_write(writer_.get(), &sample) == DDS_RETCODE_OK; }
  /// Readers matched so far.
  int Matched() const {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer_.get(), &s) == DDS_RETCODE_OK ? static_cast<int>(s.current_count) : 0;
  }
  const std::string& name() const { return name_; }
  dds_entity_t get() const { return writer_.get(); }

 private:
  std::string name_;
  Entity topic_, writer_;
};

/// Reads samples of the idlc-generated C type T; a read condition to wait on.
template <class T>
class Reader {
 public:
  Reader(const Participant& p, const dds_topic_descriptor_t* type, std::string name, Qos qos) : name_(std::move(name)) {
    topic_ = detail::CreateTopic(p, type, name_);
    dds_qos_t* q = detail::CreateQos(qos);
    reader_ = Entity(dds_create_reader(p.get(), topic_.get(), q, nullptr));
    dds_delete_qos(q);
    Check(reader_.get(), "create reader on '" + name_ + "'");
    condition_ = Entity(Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "read condition on '" + name_ + "'"));
  }
  /// Calls f(sample, info) for every valid sample received so far, oldest first, and drops
  /// them; the samples are Cyclone's (loaned) and valid only inside f. @return the count.
  template <class F>
  int Take(F&& f) {
    constexpr int kBatch = 64;
    int total = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(reader_.get(), samples, infos, kBatch, kBatch);
      if (n <= 0) return total;
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          f(*static_cast<const T*>(samples[i]), infos[i]);
          ++total;
        }
      dds_return_loan(reader_.get(), samples, n);
      if (n < kBatch) return total;
    }
  }
  int Matched() const {
    dds_subscription_matched_status_t s{};
    return dds_get_subscription_matched_status(reader_.get(), &s) == DDS_RETCODE_OK ? static_cast<int>(s.current_count) : 0;
  }
  const std::string& name() const { return name_; }
  dds_entity_t get() const { return reader_.get(); }
  dds_entity_t condition() const { return condition_.get(); }

 private:
  std::string name_;
  Entity topic_, reader_, condition_;
};

/// Waits on read conditions and one guard condition (to wake it from another thread or a
/// signal handler's flag check).
class WaitSet {
 public:
  explicit WaitSet(const Participant& p);
  void Attach(dds_entity_t condition);
  /// Blocks until a condition triggers or `timeout_ns` passes; @return whether one triggered.
  bool Wait(std::int64_t timeout_ns);
  /// Wakes Wait() at once (thread-safe).
  void Wake();

 private:
  Entity waitset_, guard_;
};

/// Sets the sequence `seq` to view `v` without copying (the sample does not own it).
template <class Seq, class V>
void View(Seq* seq, V& v) {
  seq->_buffer = v.empty() ? nullptr : v.data();
  seq->_length = seq->_maximum = static_cast<std::uint32_t>(v.size());
  seq->_release = false;
}
/// A string field viewing `s` (the sample does not own it; `s` must outlive the write).
inline char* View(const std::string& s) { return const_cast<char*>(s.c_str()); }
/// A received string field (nullptr, which DDS never delivers, reads as "").
inline std::string Text(const char* s) { return s ? std::string(s) : std::string(); }

}  // namespace contactfusion::dds
