// The Fast DDS 2.9 backend. Types come from fastddsgen (no -typeobject); conversions from
// idl/gen_messages.py. The transport comes from an XML profile loaded before any QoS is read.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "backends.hpp"
#include "fastdds_safe_type.hpp"
#include "stride/msg/fastdds_convert.hpp"

namespace stride::bus::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kParticipantProfile = "stride_participant";

std::mutex g_profiles_mutex;
std::mutex g_factory_mutex;
std::set<std::string> g_loaded_profiles;

// Loads an XML profile file once per process; throws BusError naming it when Fast DDS rejects it.
void loadProfileOnce(const std::string& path) {
  std::lock_guard lock(g_profiles_mutex);
  if (g_loaded_profiles.count(path) != 0) return;
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw BusError("stride::bus: invalid Fast DDS profile file '" + path +
                   "' (Fast DDS could not parse it)");
  }
  g_loaded_profiles.insert(path);
}

Duration_t toDuration(std::chrono::nanoseconds ns) {
  if (ns.count() == 0) return eprosima::fastrtps::c_TimeInfinite;
  return Duration_t(static_cast<std::int32_t>(ns.count() / 1'000'000'000),
                    static_cast<std::uint32_t>(ns.count() % 1'000'000'000));
}

template <class Qos>
void applyQos(const QosProfile& profile, Qos& qos) {
  qos.reliability().kind = profile.reliability == Reliability::kReliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = profile.durability == Durability::kTransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = profile.history_depth;
  qos.deadline().period = toDuration(profile.deadline);
  // no data-sharing through /dev/shm (Fast DDS turns it on for bounded types on one host): it
  // takes a path Cyclone peers do not, and stale segments make it lose samples between processes
  qos.data_sharing().off();
  // XCDR1 only: what Cyclone DDS 0.10 sends and expects for @final types
  if constexpr (requires { qos.representation(); }) {
    qos.representation().m_value.clear();
    qos.representation().m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
  } else {
    qos.type_consistency().representation.m_value.clear();
    qos.type_consistency().representation.m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
  }
}

const char* policyName(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case dds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case dds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "OTHER";
  }
}

// DDS Security with the builtin plugins (Fast DDS docs, "Security"): PKI-DH authentication,
// Access-Permissions access control and AES-GCM-GMAC cryptography, configured as participant
// properties.
void addSecurityProperties(const SecurityFiles& files, dds::DomainParticipantQos& qos) {
  auto& props = qos.properties().properties();
  auto add = [&](const char* name, const std::string& value) { props.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", fileUri(files.identity_ca));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", fileUri(files.identity_certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", fileUri(files.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", fileUri(files.permissions_ca));
  add("dds.sec.access.builtin.Access-Permissions.governance", fileUri(files.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", fileUri(files.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Remembers the remote readers and writers discovery reports (for stride-topic list).
class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    update(participant, info.info.guid(), info.status == Status::REMOVED_WRITER,
           {info.info.topicName().c_str(), info.info.typeName().c_str(), true});
  }
  void on_subscriber_discovery(dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
    update(participant, info.info.guid(), info.status == Status::REMOVED_READER,
           {info.info.topicName().c_str(), info.info.typeName().c_str(), false});
  }

  std::vector<DiscoveredEndpoint> endpoints() {
    std::lock_guard lock(mutex_);
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [guid, endpoint] : endpoints_) out.push_back(endpoint);
    return out;
  }

 private:
  void update(dds::DomainParticipant* participant, const eprosima::fastrtps::rtps::GUID_t& guid,
              bool removed, DiscoveredEndpoint endpoint) {
    if (participant != nullptr && guid.guidPrefix == participant->guid().guidPrefix) return;
    std::ostringstream key;
    key << guid;
    std::lock_guard lock(mutex_);
    if (removed) {
      endpoints_.erase(key.str());
    } else {
      endpoints_[key.str()] = std::move(endpoint);
    }
  }

  std::mutex mutex_;
  std::map<std::string, DiscoveredEndpoint> endpoints_;
};

// The DDS participant and the entities shared by its endpoints. Endpoints hold it by shared_ptr,
// so it outlives them whatever order the caller destroys things in.
class FastContext {
 public:
  FastContext(const ParticipantOptions& options, const std::string& profile)
      : security_(options.security) {
    // Fast DDS keeps profiles process-wide, so check that this very file defines ours
    if (readProfileFile(profile).find(std::string("profile_name=\"") + kParticipantProfile +
                                      "\"") == std::string::npos) {
      throw BusError("stride::bus: Fast DDS profile file '" + profile +
                     "' has no participant profile '" + kParticipantProfile + "'");
    }
    loadProfileOnce(profile);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw BusError("stride::bus: Fast DDS profile file '" + profile +
                     "' has no participant profile '" + kParticipantProfile + "'");
    }
    qos.name(options.name);
    if (options.security) addSecurityProperties(*options.security, qos);
    {
      // create it disabled and enable it once the publisher and subscriber exist; the factory's
      // setting is restored so that the bus leaves no trace in process-wide state
      std::lock_guard lock(g_factory_mutex);
      dds::DomainParticipantFactoryQos factory_qos;
      factory->get_qos(factory_qos);
      const bool autoenable = factory_qos.entity_factory().autoenable_created_entities;
      factory_qos.entity_factory().autoenable_created_entities = false;
      factory->set_qos(factory_qos);
      participant_ =
          factory->create_participant(options.domain_id, qos, &discovery_, dds::StatusMask::none());
      factory_qos.entity_factory().autoenable_created_entities = autoenable;
      factory->set_qos(factory_qos);
    }
    if (participant_ == nullptr) {
      throw BusError("stride::bus: Fast DDS could not create a participant on domain " +
                     std::to_string(options.domain_id) + " with profile '" + profile + "'" +
                     securityNote());
    }
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw BusError("stride::bus: Fast DDS could not create a publisher/subscriber");
    }
    if (participant_->enable() != ReturnCode_t::RETCODE_OK) {
      throw BusError("stride::bus: Fast DDS could not enable its participant on domain " +
                     std::to_string(options.domain_id) + securityNote());
    }
  }

  ~FastContext() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  // Registers the type (once) and creates the topic (once per name); throws on a type clash.
  template <class Plain>
  dds::Topic* acquireTopic(const TopicSpec& spec) {
    std::lock_guard lock(mutex_);
    const std::string name(spec.name);
    if (auto it = topics_.find(name); it != topics_.end()) {
      if (it->second.type_id != spec.type_id) {
        throw BusError("stride::bus: topic-type mismatch: topic '" + name + "' already carries " +
                       std::string(msg::typeName(it->second.type_id)) + ", not " +
                       std::string(spec.type_name));
      }
      ++it->second.users;
      return it->second.topic;
    }
    const std::string type_name(spec.type_name);
    if (participant_->find_type(type_name).empty()) {
      // never throws from deserialize: a malformed sample is dropped and counted (issue #16)
      auto* safe = new SafePubSubType<typename msg::fastdds::VendorType<Plain>::PubSubType>();
      dds::TypeSupport type(safe);
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw BusError("stride::bus: Fast DDS could not register type " + type_name);
      }
      undecodable_[type_name] = [safe] { return safe->rejected(); };
    }
    dds::Topic* topic = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw BusError("stride::bus: Fast DDS could not create topic '" + name + "' of type " +
                     type_name);
    }
    topics_[name] = TopicEntry{topic, spec.type_id, 1};
    return topic;
  }

  // Samples of this type that no reader of this participant could decode, so far.
  std::uint64_t undecodable(std::string_view type_name) {
    std::lock_guard lock(mutex_);
    auto it = undecodable_.find(std::string(type_name));
    return it == undecodable_.end() ? 0 : it->second();
  }

  void releaseTopic(const std::string& name) {
    std::lock_guard lock(mutex_);
    auto it = topics_.find(name);
    if (it == topics_.end() || --it->second.users > 0) return;
    participant_->delete_topic(it->second.topic);
    topics_.erase(it);
  }

  dds::Publisher* publisher() { return publisher_; }
  std::vector<DiscoveredEndpoint> discoveredEndpoints() { return discovery_.endpoints(); }
  dds::Subscriber* subscriber() { return subscriber_; }
  const std::optional<SecurityFiles>& security() const { return security_; }
  // "; DDS Security identity 'plant' (...)", or "" on an open domain
  std::string securityNote() const {
    if (!security_) return {};
    return "; DDS Security identity '" + security_->identity + "' (" +
           security_->identity_certificate + "; Fast DDS logged why above)";
  }

 private:
  struct TopicEntry {
    dds::Topic* topic{};
    msg::TypeId type_id{};
    int users{0};
  };
  std::optional<SecurityFiles> security_;
  std::mutex mutex_;
  DiscoveryListener discovery_;  // outlives participant_ (deleted in the destructor body)
  dds::DomainParticipant* participant_{};
  dds::Publisher* publisher_{};
  dds::Subscriber* subscriber_{};
  std::map<std::string, TopicEntry> topics_;
  std::map<std::string, std::function<std::uint64_t()>> undecodable_;  // by type name
};

template <class Plain>
class FastWriter final : public WriterBackend, private dds::DataWriterListener {
 public:
  using VendorType = typename msg::fastdds::VendorType<Plain>::Type;

  FastWriter(std::shared_ptr<FastContext> context, const EndpointConfig& config)
      : context_(std::move(context)), config_(config) {
    topic_ = context_->acquireTopic<Plain>(config_.topic);
    dds::DataWriterQos qos = context_->publisher()->get_default_datawriter_qos();
    applyQos(config_.topic.qos, qos);
    // a lost sample of a reliable stream is repaired after a heartbeat: 0.1 s (Cyclone's default)
    // rather than Fast DDS's 3 s
    qos.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100'000'000);
    writer_ = context_->publisher()->create_datawriter(topic_, qos, this, dds::StatusMask::all());
    if (writer_ == nullptr) {
      context_->releaseTopic(std::string(config_.topic.name));
      throw BusError("stride::bus: Fast DDS could not create a writer on '" +
                     std::string(config_.topic.name) + "'" +
                     permissionHint(context_->security(), "publishing"));
    }
  }

  ~FastWriter() override {
    writer_->set_listener(nullptr);
    context_->publisher()->delete_datawriter(writer_);
    context_->releaseTopic(std::string(config_.topic.name));
  }

  bool write(const void* plain, std::uint64_t seq, std::int64_t wall_time_ns) override {
    std::lock_guard lock(mutex_);
    msg::fastdds::toVendor(*static_cast<const Plain*>(plain), sample_);
    sample_.header().seq(seq);
    sample_.header().wall_time_ns(wall_time_ns);
    return writer_->write(&sample_);
  }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    config_.state->matchChanged(s.current_count_change);
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    config_.state->deadlineMissed(static_cast<std::uint64_t>(s.total_count_change));
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    config_.state->incompatibleQos(static_cast<std::uint64_t>(s.total_count_change),
                                   policyName(s.last_policy_id));
  }

  std::shared_ptr<FastContext> context_;
  EndpointConfig config_;
  dds::Topic* topic_{};
  dds::DataWriter* writer_{};
  std::mutex mutex_;
  VendorType sample_{};
};

template <class Plain>
class FastReader final : public ReaderBackend, private dds::DataReaderListener {
 public:
  using VendorType = typename msg::fastdds::VendorType<Plain>::Type;

  FastReader(std::shared_ptr<FastContext> context, const EndpointConfig& config, ReaderSink& sink)
      : context_(std::move(context)), config_(config), sink_(&sink) {
    topic_ = context_->acquireTopic<Plain>(config_.topic);
    undecodable_seen_ = context_->undecodable(config_.topic.type_name);
    dds::DataReaderQos qos = context_->subscriber()->get_default_datareader_qos();
    applyQos(config_.topic.qos, qos);
    reader_ = context_->subscriber()->create_datareader(topic_, qos, this, dds::StatusMask::all());
    if (reader_ == nullptr) {
      context_->releaseTopic(std::string(config_.topic.name));
      throw BusError("stride::bus: Fast DDS could not create a reader on '" +
                     std::string(config_.topic.name) + "'" +
                     permissionHint(context_->security(), "subscribing to"));
    }
  }

  ~FastReader() override {
    {
      std::lock_guard lock(mutex_);
      sink_ = nullptr;  // no delivery from here on, even from an in-flight listener call
    }
    reader_->set_listener(nullptr);
    context_->subscriber()->delete_datareader(reader_);
    context_->releaseTopic(std::string(config_.topic.name));
  }

 private:
  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || sink_ == nullptr) continue;
      msg::fastdds::fromVendor(sample_, plain_);
      sink_->deliver(&plain_);
    }
    // samples Fast DDS dropped because they did not decode (SafePubSubType)
    const std::uint64_t undecodable = context_->undecodable(config_.topic.type_name);
    for (; undecodable_seen_ < undecodable; ++undecodable_seen_) {
      config_.state->rejectInvalid("undecodable sample (malformed CDR for " +
                                   std::string(config_.topic.type_name) + ")");
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    config_.state->matchChanged(s.current_count_change);
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& s) override {
    config_.state->deadlineMissed(static_cast<std::uint64_t>(s.total_count_change));
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    config_.state->incompatibleQos(static_cast<std::uint64_t>(s.total_count_change),
                                   policyName(s.last_policy_id));
  }

  std::shared_ptr<FastContext> context_;
  EndpointConfig config_;
  dds::Topic* topic_{};
  dds::DataReader* reader_{};
  std::mutex mutex_;
  ReaderSink* sink_;
  VendorType sample_{};
  Plain plain_{};
  std::uint64_t undecodable_seen_{0};
};

class FastParticipant final : public Participant {
 public:
  FastParticipant(const ParticipantOptions& options, const std::string& profile)
      : Participant(Vendor::kFast, options.domain_id, options.name),
        context_(std::make_shared<FastContext>(options, profile)) {
    if (options.security) setSecurityIdentity(options.security->identity);
  }

  std::unique_ptr<WriterBackend> createWriter(const EndpointConfig& config) override {
    switch (config.topic.type_id) {
#define STRIDE_FAST_WRITER_CASE(Type) \
  case msg::TypeId::k##Type:          \
    return std::make_unique<FastWriter<msg::Type>>(context_, config);
      STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_FAST_WRITER_CASE)
#undef STRIDE_FAST_WRITER_CASE
      default:
        break;
    }
    throw BusError("stride::bus: type " + std::string(config.topic.type_name) +
                   " cannot be a topic (no MessageHeader)");
  }

  std::unique_ptr<ReaderBackend> createReader(const EndpointConfig& config,
                                              ReaderSink& sink) override {
    switch (config.topic.type_id) {
#define STRIDE_FAST_READER_CASE(Type) \
  case msg::TypeId::k##Type:          \
    return std::make_unique<FastReader<msg::Type>>(context_, config, sink);
      STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_FAST_READER_CASE)
#undef STRIDE_FAST_READER_CASE
      default:
        break;
    }
    throw BusError("stride::bus: type " + std::string(config.topic.type_name) +
                   " cannot be a topic (no MessageHeader)");
  }

  std::vector<DiscoveredEndpoint> discoveredEndpoints() override {
    return context_->discoveredEndpoints();
  }

 private:
  std::shared_ptr<FastContext> context_;
};

}  // namespace

std::unique_ptr<Participant> makeFastParticipant(const ParticipantOptions& options) {
  const char* env_file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  ParticipantOptions resolved = options;
  // honour Fast DDS's own variable when stride's is not set
  if (resolved.profile_file.empty() && std::getenv("STRIDE_FASTDDS_PROFILE") == nullptr &&
      env_file != nullptr && *env_file != '\0') {
    resolved.profile_file = env_file;
  }
  const std::string profile =
      resolveProfile(resolved, "STRIDE_FASTDDS_PROFILE", "fastdds_loopback.xml");
  return std::make_unique<FastParticipant>(resolved, profile);
}

}  // namespace stride::bus::detail
