#include "contactfusion/dds/entity.hpp"

#include "contactfusion/dds/security.hpp"

namespace contactfusion::dds {

dds_entity_t Check(dds_entity_t result, const std::string& what) {
  if (result < 0) throw DdsError("DDS: " + what + ": " + dds_strretcode(result));
  return result;
}

Participant::Participant(int domain, const std::string& security_dir) {
  dds_qos_t* qos = security_dir.empty() ? nullptr : CreateSecurityQos(security_dir);
  const dds_entity_t p = dds_create_participant(domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(domain), qos, nullptr);
  if (qos) dds_delete_qos(qos);
  const std::string where = "create participant on domain " + (domain < 0 ? std::string("default") : std::to_string(domain));
  entity_ = Entity(Check(p, where + (security_dir.empty() ? " (is CYCLONEDDS_URI a valid configuration?)"
                                                          : " with the security files of " + security_dir +
                                                                " (do the certificates, governance and permissions match?)")));
}

namespace detail {

Entity CreateTopic(const Participant& p, const dds_topic_descriptor_t* type, const std::string& name) {
  return Entity(Check(dds_create_topic(p.get(), type, name.c_str(), nullptr, nullptr),
                      "create topic '" + name + "' of type " + type->m_typename));
}

dds_qos_t* CreateQos(Qos qos) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, qos.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, qos.depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

}  // namespace detail

WaitSet::WaitSet(const Participant& p)
    : waitset_(Check(dds_create_waitset(p.get()), "create waitset")),
      guard_(Check(dds_create_guardcondition(p.get()), "create guard condition")) {
  Attach(guard_.get());
}

void WaitSet::Attach(dds_entity_t condition) { Check(dds_waitset_attach(waitset_.get(), condition, condition), "attach to waitset"); }

bool WaitSet::Wait(std::int64_t timeout_ns) {
  dds_attach_t triggered[16];
  const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered, 16, timeout_ns);
  bool guard = false;
  dds_take_guardcondition(guard_.get(), &guard);
  return n > 0 || guard;
}

void WaitSet::Wake() { dds_set_guardcondition(guard_.get(), true); }

}  // namespace contactfusion::dds
