// The Cyclone DDS 0.10 backend (C API). Types come from idlc through idlc_generate; conversions
// from idl/gen_messages.py. The domain is configured from an XML file (default: loopback only),
// unless $CYCLONEDDS_URI is set and stride was given no profile.
#include <dds/dds.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <regex>
#include <vector>

#include "backends.hpp"
#include "stride/msg/cyclone_convert.hpp"

namespace stride::bus::detail {
namespace {

std::string rcText(dds_return_t rc) { return dds_strretcode(rc); }

// The history depth of a Cyclone reader of a volatile topic on a domain with shared memory. Cyclone
// 0.10 makes the reader's iceoryx queue as long as its history depth; iceoryx discards the oldest
// chunk of a full queue, and DDS reliability does not cover that path. So a keep-last-1 reader lost
// every sample that arrived while the previous one was being delivered (shm_no_loss: 3.5 % at
// 1 kHz), and 16 still lost bursts on the loaded machine. 256 is iceoryx 2.0's longest queue
// (iox_cfg_max_subscriber_queue_capacity): 0.26 s of a 1 kHz stream. The listener takes every
// sample in order, and a stride Reader still offers keep-last-1 (takeLatest).
constexpr std::int32_t kShmVolatileReaderDepth = 256;

// One explicitly configured domain per domain id and process, shared by its participants.
std::mutex g_domains_mutex;
struct DomainEntry {
  dds_entity_t handle{0};
  int users{0};
  bool shared_memory{false};  // the profile turns Cyclone's iceoryx path on
};
std::map<int, DomainEntry> g_domains;

// Whether a Cyclone XML configuration turns on shared memory (<SharedMemory><Enable>true).
bool enablesSharedMemory(const std::string& xml) {
  static const std::regex kEnabled(R"(<SharedMemory\b[^>]*>[\s\S]*?<Enable>\s*true\s*</Enable>)",
                                   std::regex::icase);
  return std::regex_search(xml, kEnabled);
}

// Whether an iceoryx 2.0 RouDi answers on this machine: it binds the datagram socket /tmp/roudi
// (machine-wide, not per network namespace). Without one, Cyclone's iceoryx runtime would print
// "RouDi not found - waiting ..." and block the participant's creation forever.
bool roudiAnswers() {
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, "/tmp/roudi", sizeof address.sun_path - 1);
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  close(fd);
  return ok;
}

// Returns whether the domain uses shared memory.
bool acquireDomain(int domain_id, const std::string* profile) {
  std::lock_guard lock(g_domains_mutex);
  auto& entry = g_domains[domain_id];
  if (entry.users++ > 0 || profile == nullptr) return entry.shared_memory;
  const std::string xml = readProfileFile(*profile);
  entry.shared_memory = enablesSharedMemory(xml);
  if (entry.shared_memory && !roudiAnswers()) {
    entry.users = 0;
    throw BusError("stride::bus: Cyclone DDS profile file '" + *profile +
                   "' turns shared memory on, but no iceoryx RouDi is running (start iox-roudi, "
                   "or use deploy/launch.sh --shm cyclone)");
  }
  const dds_entity_t domain =
      dds_create_domain(static_cast<dds_domainid_t>(domain_id), xml.c_str());
  if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not-met: exists already
    entry.users = 0;
    throw BusError("stride::bus: invalid Cyclone DDS profile file '" + *profile +
                   "' (dds_create_domain: " + rcText(domain) + ")");
  }
  entry.handle = domain > 0 ? domain : 0;
  return entry.shared_memory;
}

void releaseDomain(int domain_id) {
  std::lock_guard lock(g_domains_mutex);
  auto it = g_domains.find(domain_id);
  if (it == g_domains.end() || --it->second.users > 0) return;
  if (it->second.handle > 0) dds_delete(it->second.handle);
  g_domains.erase(it);
}

dds_qos_t* makeQos(const QosProfile& profile) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       profile.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                     : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, profile.durability == Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, profile.history_depth);
  // what a transient-local writer keeps for late joiners: Cyclone takes it from the durability
  // service history (default keep-last-1), not from the writer's history
  dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, profile.history_depth,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(qos, profile.deadline.count() == 0
                             ? DDS_INFINITY
                             : static_cast<dds_duration_t>(profile.deadline.count()));
  // XCDR1: what Fast DDS 2.9 sends and expects for @final types
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

const char* policyName(std::uint32_t raw_id) {
  const auto id = static_cast<dds_qos_policy_id_t>(raw_id);
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "OTHER";
  }
}

// DDS Security with the builtin plugins of Cyclone DDS (libdds_security_auth, _ac, _crypto), set as
// participant QoS properties (the names of dds/security/dds_security_api_defs.h), so that each
// participant of a process can have its own identity. The libraries are given by full path: Debian
// installs them outside the loader's search path (STRIDE_CYCLONE_SECURITY_DIR, found by CMake).
void addSecurityProperties(const SecurityFiles& files, dds_qos_t* qos) {
  const std::string dir = STRIDE_CYCLONE_SECURITY_DIR;
  auto set = [&](const char* name, const std::string& value) {
    dds_qset_prop(qos, name, value.c_str());
  };
  set("dds.sec.auth.library.path", dir + "/libdds_security_auth.so");
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.access.library.path", dir + "/libdds_security_ac.so");
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.crypto.library.path", dir + "/libdds_security_crypto.so");
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  set("dds.sec.auth.identity_ca", fileUri(files.identity_ca));
  set("dds.sec.auth.identity_certificate", fileUri(files.identity_certificate));
  set("dds.sec.auth.private_key", fileUri(files.private_key));
  set("dds.sec.access.permissions_ca", fileUri(files.permissions_ca));
  set("dds.sec.access.governance", fileUri(files.governance));
  set("dds.sec.access.permissions", fileUri(files.permissions));
}

class CycloneContext {
 public:
  CycloneContext(const ParticipantOptions& options, const std::optional<std::string>& profile)
      : domain_id_(options.domain_id), security_(options.security) {
    shared_memory_ = acquireDomain(domain_id_, profile ? &*profile : nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, options.name.c_str());
    if (security_) addSecurityProperties(*security_, qos);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id_), qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      releaseDomain(domain_id_);
      throw BusError("stride::bus: Cyclone DDS could not create a participant on domain " +
                     std::to_string(domain_id_) + " (" + rcText(participant_) +
                     (profile ? ", profile '" + *profile + "'" : ", $CYCLONEDDS_URI") +
                     (security_
                          ? ", DDS Security identity '" + security_->identity + "' (" +
                                security_->identity_certificate + "; Cyclone DDS logged why above)"
                          : std::string()) +
                     ")");
    }
  }
  ~CycloneContext() {
    dds_delete(participant_);
    releaseDomain(domain_id_);
  }

  dds_entity_t topic(const TopicSpec& spec, const dds_topic_descriptor_t* descriptor) {
    std::lock_guard lock(mutex_);
    const std::string name(spec.name);
    if (auto it = topics_.find(name); it != topics_.end()) {
      if (it->second.type_id != spec.type_id) {
        throw BusError("stride::bus: topic-type mismatch: topic '" + name + "' already carries " +
                       std::string(msg::typeName(it->second.type_id)) + ", not " +
                       std::string(spec.type_name));
      }
      return it->second.handle;
    }
    const dds_entity_t topic =
        dds_create_topic(participant_, descriptor, name.c_str(), nullptr, nullptr);
    if (topic < 0) {
      throw BusError("stride::bus: Cyclone DDS could not create topic '" + name + "' of type " +
                     std::string(spec.type_name) + " (" + rcText(topic) + ")" +
                     permissionHint(security_, "publishing or subscribing to"));
    }
    topics_[name] = TopicEntry{topic, spec.type_id};
    return topic;
  }

  dds_entity_t participant() const { return participant_; }
  bool sharedMemory() const { return shared_memory_; }
  const std::optional<SecurityFiles>& security() const { return security_; }

  // Reads the builtin publication/subscription topics; endpoints of this participant are left out.
  std::vector<DiscoveredEndpoint> discoveredEndpoints() {
    std::lock_guard lock(mutex_);
    if (builtin_writers_ == 0) {
      builtin_writers_ =
          dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
      builtin_readers_ =
          dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
    }
    dds_guid_t own{};
    dds_get_guid(participant_, &own);
    std::vector<DiscoveredEndpoint> out;
    for (const dds_entity_t reader : {builtin_writers_, builtin_readers_}) {
      if (reader <= 0) continue;
      constexpr int kMax = 1024;
      std::vector<void*> samples(kMax, nullptr);
      std::vector<dds_sample_info_t> infos(kMax);
      const int n = dds_read(reader, samples.data(), infos.data(), kMax, kMax);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (std::memcmp(e->participant_key.v, own.v, sizeof own.v) == 0) continue;
        out.push_back({e->topic_name != nullptr ? e->topic_name : "",
                       e->type_name != nullptr ? e->type_name : "", reader == builtin_writers_});
      }
      if (n > 0) dds_return_loan(reader, samples.data(), n);
    }
    return out;
  }

 private:
  struct TopicEntry {
    dds_entity_t handle{};
    msg::TypeId type_id{};
  };
  int domain_id_;
  bool shared_memory_{false};
  std::optional<SecurityFiles> security_;
  dds_entity_t participant_{};
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;  // deleted with the participant
  dds_entity_t builtin_writers_{0}, builtin_readers_{0};
};

template <class Plain>
class CycloneWriter final : public WriterBackend {
 public:
  using VendorType = typename msg::cyclone::VendorType<Plain>::Type;

  CycloneWriter(std::shared_ptr<CycloneContext> context, const EndpointConfig& config)
      : context_(std::move(context)), config_(config) {
    const dds_entity_t topic =
        context_->topic(config_.topic, msg::cyclone::VendorType<Plain>::descriptor());
    dds_qos_t* qos = makeQos(config_.topic.qos);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_publication_matched(listener, &onMatched);
    dds_lset_offered_deadline_missed(listener, &onDeadline);
    dds_lset_offered_incompatible_qos(listener, &onIncompatible);
    writer_ = dds_create_writer(context_->participant(), topic, qos, listener);
    dds_delete_listener(listener);
    dds_delete_qos(qos);
    if (writer_ < 0) {
      throw BusError("stride::bus: Cyclone DDS could not create a writer on '" +
                     std::string(config_.topic.name) + "' (" + rcText(writer_) + ")" +
                     permissionHint(context_->security(), "publishing"));
    }
  }
  ~CycloneWriter() override { dds_delete(writer_); }  // waits for listener calls to finish

  bool write(const void* plain, std::uint64_t seq, std::int64_t wall_time_ns) override {
    std::lock_guard lock(mutex_);
    msg::cyclone::toVendor(*static_cast<const Plain*>(plain), sample_);
    sample_.header.seq = seq;
    sample_.header.wall_time_ns = wall_time_ns;
    return dds_write(writer_, &sample_) >= 0;
  }

 private:
  static void onMatched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
    static_cast<CycloneWriter*>(arg)->config_.state->matchChanged(s.current_count_change);
  }
  static void onDeadline(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
    static_cast<CycloneWriter*>(arg)->config_.state->deadlineMissed(s.total_count_change);
  }
  static void onIncompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t s,
                             void* arg) {
    static_cast<CycloneWriter*>(arg)->config_.state->incompatibleQos(s.total_count_change,
                                                                     policyName(s.last_policy_id));
  }

  std::shared_ptr<CycloneContext> context_;
  EndpointConfig config_;
  dds_entity_t writer_{};
  std::mutex mutex_;
  VendorType sample_{};
};

template <class Plain>
class CycloneReader final : public ReaderBackend {
 public:
  using VendorType = typename msg::cyclone::VendorType<Plain>::Type;

  CycloneReader(std::shared_ptr<CycloneContext> context, const EndpointConfig& config,
                ReaderSink& sink)
      : context_(std::move(context)), config_(config), sink_(&sink) {
    const dds_entity_t topic =
        context_->topic(config_.topic, msg::cyclone::VendorType<Plain>::descriptor());
    dds_qos_t* qos = makeQos(config_.topic.qos);
    // with shared memory the reader's depth is its iceoryx queue (kShmVolatileReaderDepth); not
    // for transient-local topics, whose depth is what a late joiner gets (and which stay on UDP)
    if (context_->sharedMemory() && config_.topic.qos.durability == Durability::kVolatile) {
      dds_qset_history(
          qos, DDS_HISTORY_KEEP_LAST,
          std::max<std::int32_t>(config_.topic.qos.history_depth, kShmVolatileReaderDepth));
    }
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &onData);
    dds_lset_subscription_matched(listener, &onMatched);
    dds_lset_requested_deadline_missed(listener, &onDeadline);
    dds_lset_requested_incompatible_qos(listener, &onIncompatible);
    reader_ = dds_create_reader(context_->participant(), topic, qos, listener);
    dds_delete_listener(listener);
    dds_delete_qos(qos);
    if (reader_ < 0) {
      throw BusError("stride::bus: Cyclone DDS could not create a reader on '" +
                     std::string(config_.topic.name) + "' (" + rcText(reader_) + ")" +
                     permissionHint(context_->security(), "subscribing to"));
    }
  }
  ~CycloneReader() override {
    {
      std::lock_guard lock(mutex_);
      sink_ = nullptr;
    }
    dds_delete(reader_);
  }

 private:
  static void onData(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    std::lock_guard lock(self->mutex_);
    void* samples[1] = {&self->sample_};
    dds_sample_info_t info;
    // the sample buffer is ours and the types hold no pointers, so dds_take does not allocate
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (!info.valid_data || self->sink_ == nullptr) continue;
      msg::cyclone::fromVendor(self->sample_, self->plain_);
      self->sink_->deliver(&self->plain_);
    }
  }
  static void onMatched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
    static_cast<CycloneReader*>(arg)->config_.state->matchChanged(s.current_count_change);
  }
  static void onDeadline(dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
    static_cast<CycloneReader*>(arg)->config_.state->deadlineMissed(s.total_count_change);
  }
  static void onIncompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t s,
                             void* arg) {
    static_cast<CycloneReader*>(arg)->config_.state->incompatibleQos(s.total_count_change,
                                                                     policyName(s.last_policy_id));
  }

  std::shared_ptr<CycloneContext> context_;
  EndpointConfig config_;
  dds_entity_t reader_{};
  std::mutex mutex_;
  ReaderSink* sink_;
  VendorType sample_{};
  Plain plain_{};
};

class CycloneParticipant final : public Participant {
 public:
  CycloneParticipant(const ParticipantOptions& options, const std::optional<std::string>& profile)
      : Participant(Vendor::kCyclone, options.domain_id, options.name),
        context_(std::make_shared<CycloneContext>(options, profile)) {
    if (options.security) setSecurityIdentity(options.security->identity);
  }

  std::unique_ptr<WriterBackend> createWriter(const EndpointConfig& config) override {
    switch (config.topic.type_id) {
#define STRIDE_CYCLONE_WRITER_CASE(Type) \
  case msg::TypeId::k##Type:             \
    return std::make_unique<CycloneWriter<msg::Type>>(context_, config);
      STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_CYCLONE_WRITER_CASE)
#undef STRIDE_CYCLONE_WRITER_CASE
      default:
        break;
    }
    throw BusError("stride::bus: type " + std::string(config.topic.type_name) +
                   " cannot be a topic (no MessageHeader)");
  }

  std::unique_ptr<ReaderBackend> createReader(const EndpointConfig& config,
                                              ReaderSink& sink) override {
    switch (config.topic.type_id) {
#define STRIDE_CYCLONE_READER_CASE(Type) \
  case msg::TypeId::k##Type:             \
    return std::make_unique<CycloneReader<msg::Type>>(context_, config, sink);
      STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_CYCLONE_READER_CASE)
#undef STRIDE_CYCLONE_READER_CASE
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
  std::shared_ptr<CycloneContext> context_;
};

}  // namespace

std::unique_ptr<Participant> makeCycloneParticipant(const ParticipantOptions& options) {
  std::optional<std::string> profile;
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const char* stride_env = std::getenv("STRIDE_CYCLONEDDS_PROFILE");
  const bool use_uri = options.profile_file.empty() &&
                       (stride_env == nullptr || *stride_env == '\0') && uri != nullptr &&
                       *uri != '\0';
  if (!use_uri)
    profile = resolveProfile(options, "STRIDE_CYCLONEDDS_PROFILE", "cyclonedds_loopback.xml");
  return std::make_unique<CycloneParticipant>(options, profile);
}

}  // namespace stride::bus::detail
