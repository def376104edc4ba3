// The in-process backend: the bus API inside one process, with DDS semantics where they matter
// to services: matching by topic name and type, request-offered QoS checks, keep-last history,
// transient-local late joiners, deadlines, matched/unmatched events. Delivery is synchronous in
// the writer's thread, so a closed loop in one gtest is deterministic.
#include <algorithm>
#include <condition_variable>
#include <map>
#include <thread>
#include <vector>

#include "backends.hpp"

namespace stride::bus::detail {
namespace {

struct InprocDomain;

// Deadline bookkeeping shared by writers and readers: next_due 0 means "not started" (the first
// sample starts the clock, as in Fast DDS and Cyclone).
struct DeadlineClock {
  std::int64_t period_ns{0};
  std::atomic<std::int64_t> next_due_ns{0};

  void restart(std::int64_t now) {
    if (period_ns > 0) next_due_ns.store(now + period_ns, std::memory_order_relaxed);
  }
  std::uint64_t missed(std::int64_t now) {
    std::int64_t due = next_due_ns.load(std::memory_order_relaxed);
    if (period_ns <= 0 || due == 0 || now <= due) return 0;
    const std::int64_t periods = 1 + (now - due) / period_ns;
    if (!next_due_ns.compare_exchange_strong(due, due + periods * period_ns)) return 0;
    return static_cast<std::uint64_t>(periods);
  }
};

struct ReaderCore {
  const void* owner{};  // the participant, to tell own endpoints from others'
  TopicSpec topic;
  std::shared_ptr<EndpointState> state;
  std::recursive_mutex mutex;  // guards sink against concurrent destruction
  ReaderSink* sink{};
  DeadlineClock deadline;

  void deliver(const void* plain) {
    std::lock_guard lock(mutex);
    if (sink == nullptr) return;
    deadline.restart(monotonicNowNs());
    sink->deliver(plain);
  }
};

struct WriterCore {
  const void* owner{};
  TopicSpec topic;
  const TypeOps* ops{};
  std::shared_ptr<EndpointState> state;
  std::recursive_mutex mutex;  // guards matched and history
  std::vector<std::shared_ptr<ReaderCore>> matched;
  void* scratch{};             // the stamped copy being sent
  std::vector<void*> history;  // transient-local: the last history_depth samples, ring
  std::size_t history_count{0}, history_next{0};
  DeadlineClock deadline;
};

struct InprocTopic {
  msg::TypeId type_id{};
  std::string type_name;
  std::vector<WriterCore*> writers;
  std::vector<std::shared_ptr<ReaderCore>> readers;
};

struct InprocDomain {
  explicit InprocDomain(int id) : domain_id(id) {
    monitor = std::thread([this] { monitorLoop(); });
  }
  ~InprocDomain() {
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    wake.notify_all();
    monitor.join();
  }

  // checks deadlines every millisecond while some endpoint has one
  void monitorLoop() {
    std::unique_lock lock(mutex);
    while (!stopping) {
      if (deadline_endpoints == 0) {
        wake.wait(lock);
        continue;
      }
      wake.wait_for(lock, std::chrono::milliseconds(1));
      const std::int64_t now = monotonicNowNs();
      for (auto& [name, topic] : topics) {
        for (WriterCore* w : topic.writers) w->state->deadlineMissed(w->deadline.missed(now));
        for (auto& r : topic.readers) r->state->deadlineMissed(r->deadline.missed(now));
      }
    }
  }

  InprocTopic& topicFor(const TopicSpec& spec) {
    auto [it, inserted] = topics.try_emplace(std::string(spec.name));
    InprocTopic& topic = it->second;
    if (inserted) {
      topic.type_id = spec.type_id;
      topic.type_name = std::string(spec.type_name);
    } else if (topic.type_id != spec.type_id) {
      throw BusError("stride::bus: topic-type mismatch: inproc topic '" + std::string(spec.name) +
                     "' already carries " + topic.type_name + ", not " +
                     std::string(spec.type_name));
    }
    return topic;
  }

  void dropTopicIfEmpty(const std::string& name) {
    auto it = topics.find(name);
    if (it != topics.end() && it->second.writers.empty() && it->second.readers.empty()) {
      topics.erase(it);
    }
  }

  // matches w and r if their QoS allow it (caller holds mutex); returns true when matched
  bool tryMatch(WriterCore& w, const std::shared_ptr<ReaderCore>& r) {
    if (const char* policy = incompatiblePolicy(w.topic.qos, r->topic.qos)) {
      w.state->incompatibleQos(1, policy);
      r->state->incompatibleQos(1, policy);
      return false;
    }
    {
      std::lock_guard wlock(w.mutex);
      w.matched.push_back(r);
    }
    w.state->matchChanged(+1);
    r->state->matchChanged(+1);
    return true;
  }

  int domain_id;
  std::recursive_mutex mutex;
  std::condition_variable_any wake;
  bool stopping{false};
  int deadline_endpoints{0};
  std::map<std::string, InprocTopic> topics;
  std::thread monitor;
};

std::mutex g_registry_mutex;
std::map<int, std::weak_ptr<InprocDomain>> g_registry;

std::shared_ptr<InprocDomain> domainFor(int id) {
  std::lock_guard lock(g_registry_mutex);
  auto& weak = g_registry[id];
  auto domain = weak.lock();
  if (!domain) {
    domain = std::make_shared<InprocDomain>(id);
    weak = domain;
  }
  return domain;
}

class InprocWriter final : public WriterBackend {
 public:
  InprocWriter(std::shared_ptr<InprocDomain> domain, const EndpointConfig& config,
               const void* owner)
      : domain_(std::move(domain)) {
    core_.owner = owner;
    core_.topic = config.topic;
    core_.ops = config.ops;
    core_.state = config.state;
    core_.scratch = core_.ops->create();
    core_.deadline.period_ns = config.topic.qos.deadline.count();
    if (config.topic.qos.durability == Durability::kTransientLocal) {
      for (int i = 0; i < config.topic.qos.history_depth; ++i) {
        core_.history.push_back(core_.ops->create());
      }
    }
    std::lock_guard lock(domain_->mutex);
    InprocTopic& topic = domain_->topicFor(core_.topic);
    topic.writers.push_back(&core_);
    if (core_.deadline.period_ns > 0) ++domain_->deadline_endpoints;
    domain_->wake.notify_all();
    for (auto& reader : topic.readers) domain_->tryMatch(core_, reader);
  }

  ~InprocWriter() override {
    {
      std::lock_guard lock(domain_->mutex);
      auto& topic = domain_->topics.at(std::string(core_.topic.name));
      std::erase(topic.writers, &core_);
      if (core_.deadline.period_ns > 0) --domain_->deadline_endpoints;
      std::lock_guard wlock(core_.mutex);
      for (auto& reader : core_.matched) {
        reader->state->matchChanged(-1);
        core_.state->matchChanged(-1);
      }
      core_.matched.clear();
      domain_->dropTopicIfEmpty(std::string(core_.topic.name));
    }
    core_.ops->destroy(core_.scratch);
    for (void* sample : core_.history) core_.ops->destroy(sample);
  }

  bool write(const void* plain, std::uint64_t seq, std::int64_t wall_time_ns) override {
    std::lock_guard lock(core_.mutex);
    core_.ops->copy(core_.scratch, plain);
    core_.ops->stamp(core_.scratch, seq, wall_time_ns);
    if (!core_.history.empty()) {
      core_.ops->copy(core_.history[core_.history_next], core_.scratch);
      core_.history_next = (core_.history_next + 1) % core_.history.size();
      core_.history_count = std::min(core_.history_count + 1, core_.history.size());
    }
    core_.deadline.restart(wall_time_ns);
    // index loop: a callback may create a reader that matches this writer (vector may grow)
    for (std::size_t i = 0; i < core_.matched.size(); ++i) core_.matched[i]->deliver(core_.scratch);
    return true;
  }

  WriterCore& core() { return core_; }

 private:
  std::shared_ptr<InprocDomain> domain_;
  WriterCore core_;
};

class InprocReader final : public ReaderBackend {
 public:
  InprocReader(std::shared_ptr<InprocDomain> domain, const EndpointConfig& config, ReaderSink& sink,
               const void* owner)
      : domain_(std::move(domain)), core_(std::make_shared<ReaderCore>()) {
    core_->owner = owner;
    core_->topic = config.topic;
    core_->state = config.state;
    core_->sink = &sink;
    core_->deadline.period_ns = config.topic.qos.deadline.count();
    std::lock_guard lock(domain_->mutex);
    InprocTopic& topic = domain_->topicFor(core_->topic);
    topic.readers.push_back(core_);
    if (core_->deadline.period_ns > 0) ++domain_->deadline_endpoints;
    domain_->wake.notify_all();
    for (WriterCore* writer : topic.writers) {
      if (!domain_->tryMatch(*writer, core_)) continue;
      // late joiner: the writer's kept samples, oldest first
      if (core_->topic.qos.durability != Durability::kTransientLocal) continue;
      std::lock_guard wlock(writer->mutex);
      const std::size_t n = writer->history.size();
      const std::size_t first = (writer->history_next + n - writer->history_count) % (n ? n : 1);
      const std::size_t take = std::min<std::size_t>(
          writer->history_count, static_cast<std::size_t>(core_->topic.qos.history_depth));
      for (std::size_t k = writer->history_count - take; k < writer->history_count; ++k) {
        core_->deliver(writer->history[(first + k) % n]);
      }
    }
  }

  ~InprocReader() override {
    {
      std::lock_guard lock(domain_->mutex);
      auto& topic = domain_->topics.at(std::string(core_->topic.name));
      std::erase(topic.readers, core_);
      if (core_->deadline.period_ns > 0) --domain_->deadline_endpoints;
      for (WriterCore* writer : topic.writers) {
        std::lock_guard wlock(writer->mutex);
        auto it = std::find(writer->matched.begin(), writer->matched.end(), core_);
        if (it == writer->matched.end()) continue;
        writer->matched.erase(it);
        writer->state->matchChanged(-1);
        core_->state->matchChanged(-1);
      }
      domain_->dropTopicIfEmpty(std::string(core_->topic.name));
    }
    std::lock_guard lock(core_->mutex);
    core_->sink = nullptr;
  }

 private:
  std::shared_ptr<InprocDomain> domain_;
  std::shared_ptr<ReaderCore> core_;
};

class InprocParticipant final : public Participant {
 public:
  explicit InprocParticipant(const ParticipantOptions& options)
      : Participant(Vendor::kInproc, options.domain_id, options.name),
        domain_(domainFor(options.domain_id)) {}

  std::unique_ptr<WriterBackend> createWriter(const EndpointConfig& config) override {
    return std::make_unique<InprocWriter>(domain_, config, this);
  }
  std::unique_ptr<ReaderBackend> createReader(const EndpointConfig& config,
                                              ReaderSink& sink) override {
    return std::make_unique<InprocReader>(domain_, config, sink, this);
  }

  std::vector<DiscoveredEndpoint> discoveredEndpoints() override {
    std::vector<DiscoveredEndpoint> out;
    std::lock_guard lock(domain_->mutex);
    for (const auto& [name, topic] : domain_->topics) {
      for (const WriterCore* w : topic.writers) {
        if (w->owner != this) out.push_back({name, topic.type_name, true});
      }
      for (const auto& r : topic.readers) {
        if (r->owner != this) out.push_back({name, topic.type_name, false});
      }
    }
    return out;
  }

 private:
  std::shared_ptr<InprocDomain> domain_;
};

}  // namespace

std::unique_ptr<Participant> makeInprocParticipant(const ParticipantOptions& options) {
  return std::make_unique<InprocParticipant>(options);
}

}  // namespace stride::bus::detail
