// stride-topic: the first tool to reach for when a deployment misbehaves.
//
//   stride-topic list [--wait S]                    table topics with live writers/readers and QoS,
//                                                   plus endpoints outside the table (type
//                                                   mismatches)
//   stride-topic echo TOPIC [--count N]             samples as JSON, one per line
//   stride-topic hz TOPIC [--window S]              receive rate and deadline misses
//   stride-topic pub TOPIC [--rate HZ] [--count N]  publishes default-valued samples (for checks)
// Common options: --dds fast|cyclone|inproc (else $STRIDE_DDS), --domain N (else $STRIDE_DOMAIN),
// --duration S (stop after S seconds; default: until Ctrl-C, or --count).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "topic_options.hpp"

namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

using Options = stride::bus::tools::TopicOptions;

[[noreturn]] void usage(const std::string& error) {
  std::fprintf(stderr,
               "stride-topic: %s\n"
               "usage: stride-topic list|echo TOPIC|hz TOPIC|pub TOPIC [--dds fast|cyclone|inproc]"
               " [--domain N] [--count N] [--duration S] [--window S] [--rate HZ] [--wait S]\n",
               error.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  try {
    return stride::bus::tools::parseTopicOptions(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const stride::bus::tools::TopicUsageError& e) {
    usage(e.what());
  }
}

bool timeUp(const Options& o, Clock::time_point start) {
  if (g_stop) return true;
  return o.duration_s > 0 && Clock::now() - start > std::chrono::duration<double>(o.duration_s);
}

std::string qosText(const stride::bus::QosProfile& q) {
  using stride::bus::Durability;
  using stride::bus::Reliability;
  std::string s = q.reliability == Reliability::kReliable ? "reliable" : "best-effort";
  s += q.durability == Durability::kTransientLocal ? ",transient-local" : ",volatile";
  s += ",keep-last-" + std::to_string(q.history_depth);
  if (q.deadline.count() > 0) {
    s += ",deadline=" + std::to_string(q.deadline.count() / 1'000'000) + "ms";
  }
  return s;
}

int list(stride::bus::Participant& participant, const Options& o) {
  // one reader per table topic (it counts samples), then what discovery saw during the wait
  struct Row {
    const stride::bus::TopicSpec* spec;
    std::function<stride::bus::EndpointStatus()> status;
    std::shared_ptr<void> reader;
  };
  std::vector<Row> rows;
  for (const auto& spec : stride::bus::topics::kAll) {
    stride::bus::topics::visit(spec, [&](auto topic) {
      using T = typename decltype(topic)::Type;
      auto reader = std::make_shared<stride::bus::Reader<T>>(participant, topic);
      rows.push_back({&spec, [reader] { return reader->status(); }, reader});
    });
  }
  const auto start = Clock::now();
  while (!g_stop && Clock::now() - start < std::chrono::duration<double>(o.wait_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // (topic, type) -> writers, readers of other participants
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> seen;
  for (const auto& e : participant.discoveredEndpoints()) {
    auto& counts = seen[{e.topic, e.type}];
    (e.is_writer ? counts.first : counts.second) += 1;
  }
  std::printf("%-26s %-26s %-8s %-8s %-8s %s\n", "TOPIC", "TYPE", "WRITERS", "READERS", "SAMPLES",
              "QOS");
  for (const auto& row : rows) {
    const auto s = row.status();
    const std::string name(row.spec->name), type(row.spec->type_name);
    const auto counts = seen.count({name, type}) ? seen[{name, type}] : std::pair<int, int>{0, 0};
    std::printf("%-26s %-26s %-8d %-8d %-8llu %s%s\n", name.c_str(), type.c_str(), counts.first,
                counts.second, static_cast<unsigned long long>(s.samples),
                qosText(row.spec->qos).c_str(),
                s.incompatible_qos > 0 ? "  (writers with incompatible QoS seen)" : "");
    seen.erase({name, type});
  }
  // what is left is outside the table: another type on a table name, or an unknown topic
  for (const auto& [key, counts] : seen) {
    const stride::bus::TopicSpec* spec = stride::bus::topics::find(key.first);
    const std::string note = spec != nullptr
                                 ? "TYPE MISMATCH: the table says " + std::string(spec->type_name)
                                 : "not in the topic table";
    std::printf("%-26s %-26s %-8d %-8d %-8s %s\n", key.first.c_str(), key.second.c_str(),
                counts.first, counts.second, "-", note.c_str());
  }
  return 0;
}

template <class T>
int echo(stride::bus::Participant& participant, const stride::bus::Topic<T>& topic,
         const Options& o) {
  stride::bus::Reader<T> reader(participant, topic);
  T sample;
  long printed = 0;
  const auto start = Clock::now();
  std::string line;
  while (!timeUp(o, start) && (o.count == 0 || printed < o.count)) {
    if (!reader.waitFor(sample, std::chrono::milliseconds(100))) continue;
    line.clear();
    stride::msg::appendJson(line, sample);
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    ++printed;
  }
  if (reader.status().rejected_invalid > 0) {
    std::fprintf(stderr, "stride-topic: %llu samples rejected (non-finite values)\n",
                 static_cast<unsigned long long>(reader.status().rejected_invalid));
  }
  return 0;
}

template <class T>
int hz(stride::bus::Participant& participant, const stride::bus::Topic<T>& topic,
       const Options& o) {
  // what the callback touches is declared before the reader, so that it outlives the reader:
  // the callback runs on a middleware thread until the reader is gone
  std::mutex mutex;
  std::vector<double> stamps;  // arrival times in the current window, s
  stamps.reserve(100000);
  stride::bus::Reader<T> reader(participant, topic);
  reader.onData([&](const T&) {
    std::lock_guard lock(mutex);
    stamps.push_back(std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
  });
  const auto start = Clock::now();
  auto window_start = start;
  long windows = 0;
  while (!timeUp(o, start) && (o.count == 0 || windows < o.count)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - window_start).count();
    if (elapsed < o.window_s) continue;
    std::vector<double> window;
    {
      std::lock_guard lock(mutex);
      window.swap(stamps);
      stamps.reserve(100000);
    }
    double min_dt = 0, max_dt = 0;
    for (std::size_t i = 1; i < window.size(); ++i) {
      const double dt = window[i] - window[i - 1];
      min_dt = i == 1 ? dt : std::min(min_dt, dt);
      max_dt = std::max(max_dt, dt);
    }
    const auto s = reader.status();
    std::printf(
        "%.*s: rate %.1f Hz (%zu samples in %.2f s), dt min %.3f ms max %.3f ms, writers %lld, "
        "deadline missed %llu, rejected %llu\n",
        static_cast<int>(topic.spec.name.size()), topic.spec.name.data(),
        static_cast<double>(window.size()) / elapsed, window.size(), elapsed, min_dt * 1e3,
        max_dt * 1e3, static_cast<long long>(s.matched),
        static_cast<unsigned long long>(s.deadline_missed),
        static_cast<unsigned long long>(s.rejected_invalid));
    std::fflush(stdout);
    window_start = now;
    ++windows;
  }
  return 0;
}

template <class T>
int pub(stride::bus::Participant& participant, const stride::bus::Topic<T>& topic,
        const Options& o) {
  stride::bus::Writer<T> writer(participant, topic);
  T sample{};
  sample.header.source_id.assign("stride-topic");
  const auto period = std::chrono::duration<double>(o.rate_hz > 0 ? 1.0 / o.rate_hz : 0.1);
  const auto start = Clock::now();
  auto next = start;
  long sent = 0;
  while (!timeUp(o, start) && (o.count == 0 || sent < o.count)) {
    sample.header.sim_time_ns = static_cast<std::int64_t>(sent) * 1'000'000;
    if (writer.write(sample)) ++sent;
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  // let reliable readers catch the last sample before the writer goes
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::printf("stride-topic: published %ld samples on %.*s\n", sent,
              static_cast<int>(topic.spec.name.size()), topic.spec.name.data());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    auto participant =
        stride::bus::makeParticipant({.vendor = stride::bus::vendorFromArgs(argc, argv),
                                      .domain_id = stride::bus::domainFromArgs(argc, argv),
                                      .name = "stride-topic"});
    if (options.command == "list") return list(*participant, options);
    const stride::bus::TopicSpec* spec = stride::bus::topics::find(options.topic);
    if (spec == nullptr) {
      std::string names;
      for (const auto& t : stride::bus::topics::kAll) {
        names += ' ';
        names += t.name;
      }
      std::fprintf(stderr, "stride-topic: unknown topic '%s'; known:%s\n", options.topic.c_str(),
                   names.c_str());
      return 2;
    }
    int rc = 0;
    stride::bus::topics::visit(*spec, [&](auto topic) {
      if (options.command == "echo") rc = echo(*participant, topic, options);
      if (options.command == "hz") rc = hz(*participant, topic, options);
      if (options.command == "pub") rc = pub(*participant, topic, options);
    });
    return rc;
  } catch (const stride::bus::BusError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
