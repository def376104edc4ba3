// The conformance cases (see cases.hpp and docs/conformance.md).
#include "stride/conformance/cases.hpp"

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "stride/conformance/fill.hpp"
#include "stride/conformance/fill_check.hpp"
#include "stride/test_support/wait.hpp"

namespace stride::conformance {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using bus::Durability;
using bus::QosOverride;
using bus::QosProfile;
using bus::Reliability;
using stride::test_support::waitUntil;

CaseResult pass(std::string message) { return {true, std::move(message)}; }
CaseResult fail(std::string message) { return {false, std::move(message)}; }

std::unique_ptr<bus::Participant> open(const CaseOptions& o, int domain_offset,
                                       const std::string& name) {
  return bus::makeParticipant(
      {.vendor = o.vendor, .domain_id = o.domain + domain_offset, .name = name});
}

// ---- the control channel ------------------------------------------------------------------
// Each side writes notes ("data", "ok", "fail: ...") on its own topic and reads the other's.
// Reliable and transient-local with a deep history, so no note is lost to timing.
constexpr QosProfile kChannelQos{Reliability::kReliable, Durability::kTransientLocal, 32,
                                 std::chrono::nanoseconds(0)};
constexpr auto kToSub = bus::makeTopic<msg::LockstepAck>("conformance/control_to_sub", kChannelQos);
constexpr auto kToPub = bus::makeTopic<msg::LockstepAck>("conformance/control_to_pub", kChannelQos);

class Channel {
 public:
  Channel(bus::Participant& participant, Role role)
      : writer_(participant, role == Role::kPub ? kToSub : kToPub),
        reader_(participant, role == Role::kPub ? kToPub : kToSub) {
    reader_.onData([this](const msg::LockstepAck& note) {
      std::lock_guard lock(mutex_);
      notes_.insert(std::string(note.service.view()));
    });
  }

  void send(std::string_view note) {
    msg::LockstepAck m{};
    m.service.assign(note);
    m.header.source_id.assign("conformance");
    (void)writer_.write(m);
  }

  // Non-blocking: nullopt while `note` has not come; "" when it came; the other side's failure
  // note when that came instead.
  std::optional<std::string> check(std::string_view note) {
    std::lock_guard lock(mutex_);
    for (const auto& n : notes_) {
      if (n.rfind("fail", 0) == 0) return "the other side failed: " + n;
    }
    if (notes_.count(std::string(note)) != 0) return std::string();
    return std::nullopt;
  }

  // Waits for `note` from the other side. Returns "" when it came, else the reason it did not
  // (the other side's failure note, or a timeout).
  std::string await(std::string_view note, Clock::time_point deadline) {
    std::string failure;
    const bool got = waitUntil(
        [&] {
          std::lock_guard lock(mutex_);
          for (const auto& n : notes_) {
            if (n.rfind("fail", 0) == 0) failure = n;
          }
          return !failure.empty() || notes_.count(std::string(note)) != 0;
        },
        deadline);
    if (!failure.empty()) return "the other side failed: " + failure;
    if (!got) return "timed out waiting for the other side's '" + std::string(note) + "'";
    return {};
  }

 private:
  bus::Writer<msg::LockstepAck> writer_;
  bus::Reader<msg::LockstepAck> reader_;
  std::mutex mutex_;
  std::set<std::string> notes_;
};

// A side that fails tells the other side (best effort), so the pair fails fast and both logs
// carry the reason.
CaseResult failAndTell(Channel& channel, std::string message) {
  // print first: the reason must reach the log even if the vendor aborts while shutting down
  std::fprintf(stderr, "failing: %s\n", message.c_str());
  std::fflush(stderr);
  std::string note = "fail: " + message;
  if (note.size() > 31) note.resize(31);
  channel.send(note);
  std::this_thread::sleep_for(100ms);  // let the note leave before the participant goes
  return fail(std::move(message));
}

// ---- the closing handshake -----------------------------------------------------------------
// A side must not leave while the other still needs it: the DDS entities of a side that exits go
// away with it, and the other side's pending checks (e.g. the writer's incompatible-QoS event,
// which a Cyclone writer raises only once it has discovered the reader) or the delivery of its
// last note would then race the exit. So every case ends with the same three steps:
//   sub: sends its final note ("ok", "missed", ...), then awaits the publisher's "done";
//   pub: runs its own last checks, then sends "done" (or "fail: ..."), then awaits "bye";
//   sub: on "done" sends "bye" and leaves.
// Each note is sent by a side that stays until the note's receipt is confirmed by the next one,
// except "bye", whose loss costs only the publisher's linger (kByeWait), never a verdict.
constexpr auto kByeWait = 3s;

// Publisher side, after its verdict is known and it passed.
CaseResult finishPub(Channel& channel, CaseResult result) {
  channel.send("done");
  (void)channel.await("bye", Clock::now() + kByeWait);  // not an assertion: see above
  return result;
}

// Subscriber side, after it sent its final note and passed; fails when the publisher fails or
// never confirms.
CaseResult finishSub(Channel& channel, CaseResult result, Clock::time_point deadline) {
  if (auto why = channel.await("done", deadline); !why.empty()) return fail(why);
  channel.send("bye");
  std::this_thread::sleep_for(100ms);  // let "bye" leave before the participant goes
  return result;
}

std::string describe(const bus::EndpointStatus& s) {
  return "samples=" + std::to_string(s.samples) + " matched=" + std::to_string(s.matched) +
         " matched_total=" + std::to_string(s.matched_total) +
         " unmatched_total=" + std::to_string(s.unmatched_total) +
         " deadline_missed=" + std::to_string(s.deadline_missed) +
         " incompatible_qos=" + std::to_string(s.incompatible_qos);
}

// ---- fields: every field of every message type arrives intact --------------------------------
// Seed of the pattern a sample with header.seq carries: odd seqs seed 0, even seqs seed 1, so both
// boolean patterns (see Filler) cross the wire.
std::uint32_t seedOf(std::uint64_t seq) { return seq % 2 == 1 ? 0u : 1u; }

template <class T>
T pattern(std::uint32_t seed) {
  T m{};
  Filler f(seed);
  fill(m, f);
  return m;
}

class AnyWriter {
 public:
  virtual ~AnyWriter() = default;
  virtual void writeNext() = 0;
};

template <class T>
class PatternWriter final : public AnyWriter {
 public:
  PatternWriter(bus::Participant& p, const bus::Topic<T>& topic)
      : writer_(p, topic), corrupt_(std::getenv("STRIDE_CONFORMANCE_CORRUPT") != nullptr) {}
  void writeNext() override {
    T m = pattern<T>(seedOf(writer_.lastSeq() + 1));
    // self-test of the suite (ctest conformance.fields.detects_corruption): one field off by one
    if (corrupt_) m.header.sim_time_ns += 1;
    (void)writer_.write(m);
  }

 private:
  bus::Writer<T> writer_;
  bool corrupt_;
};

class AnyChecker {
 public:
  virtual ~AnyChecker() = default;
  virtual bool complete() const = 0;
  virtual std::string failure() const = 0;
  virtual std::string_view topic() const = 0;
};

// Checks every received sample against the pattern of its seq, field by field (generated equality;
// on a mismatch the first differing JSON field is reported).
template <class T>
class PatternChecker final : public AnyChecker {
 public:
  PatternChecker(bus::Participant& p, const bus::Topic<T>& topic, std::int64_t start_ns)
      : topic_(topic.spec.name), start_ns_(start_ns), reader_(p, topic) {
    reader_.onData([this](const T& got) { check(got); });
  }
  bool complete() const override { return seen_[0] && seen_[1]; }
  std::string failure() const override {
    std::lock_guard lock(mutex_);
    return failure_;
  }
  std::string_view topic() const override { return topic_; }

 private:
  void check(const T& got) {
    T expected = pattern<T>(seedOf(got.header.seq));
    // the bus stamps these two; everything else must be exactly what the writer filled in
    expected.header.seq = got.header.seq;
    expected.header.wall_time_ns = got.header.wall_time_ns;
    std::string problem;
    const std::int64_t now = bus::detail::monotonicNowNs();
    if (got.header.seq == 0) {
      problem = "header.seq is 0 (the bus numbers samples from 1)";
    } else if (got.header.wall_time_ns < start_ns_ - 60'000'000'000 ||
               got.header.wall_time_ns > now) {
      problem = "header.wall_time_ns " + std::to_string(got.header.wall_time_ns) +
                " is not a recent CLOCK_MONOTONIC stamp";
    } else if (!(got == expected)) {
      problem = "sample seq " + std::to_string(got.header.seq) + " differs at " +
                firstDifference(msg::toJson(expected), msg::toJson(got));
    }
    if (!problem.empty()) {
      std::lock_guard lock(mutex_);
      if (failure_.empty()) failure_ = std::string(topic_) + ": " + problem;
      return;
    }
    seen_[seedOf(got.header.seq)] = true;
  }

  std::string_view topic_;
  std::int64_t start_ns_;
  std::atomic<bool> seen_[2]{false, false};
  mutable std::mutex mutex_;
  std::string failure_;
  bus::Reader<T> reader_;  // last: destroyed (and callbacks stopped) first
};

// Before anything crosses the wire: the pattern of every type leaves no field at its default.
std::string checkPatternsComplete() {
  std::string problems;
  for (const auto& spec : bus::topics::kAll) {
    bus::topics::visit(spec, [&](auto topic) {
      using T = typename decltype(topic)::Type;
      for (std::uint32_t seed : {0u, 1u}) {
        // seed 0 sets every boolean true, seed 1 alternates them (see Filler)
        const std::string where = defaultLeaf(msg::toJson(pattern<T>(seed)), seed == 0);
        if (!where.empty() && where != "header.seq" && where != "header.wall_time_ns") {
          problems +=
              std::string(spec.name) + " seed " + std::to_string(seed) + ": " + where + "; ";
        }
      }
    });
  }
  return problems;
}

CaseResult fieldsPub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  if (auto problem = checkPatternsComplete(); !problem.empty()) {
    return failAndTell(channel, "fill pattern incomplete: " + problem);
  }
  std::vector<std::unique_ptr<AnyWriter>> writers;
  for (const auto& spec : bus::topics::kAll) {
    bus::topics::visit(spec, [&](auto topic) {
      using T = typename decltype(topic)::Type;
      writers.push_back(std::make_unique<PatternWriter<T>>(*participant, topic));
    });
  }
  std::optional<std::string> outcome;
  const std::string_view awaited = "ok";
  // keep writing (both patterns alternately) until the subscriber has checked everything
  while (!(outcome = channel.check(awaited)) && Clock::now() < deadline) {
    for (auto& w : writers) w->writeNext();
    std::this_thread::sleep_for(10ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  return finishPub(channel, pass("all " + std::to_string(writers.size()) +
                                 " topic types written; subscriber confirmed"));
}

CaseResult fieldsSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  if (auto problem = checkPatternsComplete(); !problem.empty()) {
    return failAndTell(channel, "fill pattern incomplete: " + problem);
  }
  const std::int64_t start = bus::detail::monotonicNowNs();
  std::vector<std::unique_ptr<AnyChecker>> checkers;
  for (const auto& spec : bus::topics::kAll) {
    bus::topics::visit(spec, [&](auto topic) {
      using T = typename decltype(topic)::Type;
      checkers.push_back(std::make_unique<PatternChecker<T>>(*participant, topic, start));
    });
  }
  std::string failure;
  const bool done = waitUntil(
      [&] {
        bool all = true;
        for (const auto& c : checkers) {
          if (failure.empty()) failure = c->failure();
          all = all && c->complete();
        }
        return !failure.empty() || all;
      },
      deadline);
  if (!failure.empty()) return failAndTell(channel, failure);
  if (!done) {
    std::string missing;
    for (const auto& c : checkers) {
      if (!c->complete()) missing += std::string(c->topic()) + " ";
    }
    return failAndTell(channel, "no intact sample of both patterns on: " + missing);
  }
  channel.send("ok");
  return finishSub(channel,
                   pass("every field of all " + std::to_string(checkers.size()) +
                        " topic types arrived intact, both patterns"),
                   deadline);
}

// ---- deadlines -----------------------------------------------------------------------------
constexpr auto kDeadlineTopic = bus::makeTopic<msg::VelocityCommand>(
    "conformance/deadline",
    QosProfile{Reliability::kReliable, Durability::kVolatile, 1, std::chrono::nanoseconds(0)});

msg::VelocityCommand command(double vx) {
  msg::VelocityCommand m{};
  m.vx = vx;
  m.header.source_id.assign("conformance");
  return m;
}

// writer offers 100 ms, reader requests 200 ms: compatible (offered <= requested), data flows.
CaseResult deadlineCompatiblePub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  bus::Writer<msg::VelocityCommand> writer(*participant, kDeadlineTopic, {.deadline = 100ms});
  std::optional<std::string> outcome;
  const std::string_view awaited = "ok";
  for (int i = 1; !(outcome = channel.check(awaited)) && Clock::now() < deadline; ++i) {
    (void)writer.write(command(i));
    std::this_thread::sleep_for(20ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  const auto s = writer.status();
  if (s.incompatible_qos != 0)
    return failAndTell(channel, "writer saw incompatible QoS: " + describe(s));
  return finishPub(channel,
                   pass("offered 100 ms / requested 200 ms: data flowed, no incompatible QoS"));
}

CaseResult deadlineCompatibleSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  bus::Reader<msg::VelocityCommand> reader(*participant, kDeadlineTopic, {.deadline = 200ms});
  if (!waitUntil([&] { return reader.status().samples >= 10; }, deadline)) {
    return failAndTell(channel, "compatible deadlines but no data: " + describe(reader.status()));
  }
  const auto s = reader.status();
  if (s.incompatible_qos != 0) return failAndTell(channel, "incompatible QoS: " + describe(s));
  channel.send("ok");
  return finishSub(channel,
                   pass("received " + std::to_string(s.samples) + " samples, no incompatible QoS"),
                   deadline);
}

// writer offers 200 ms, reader requests 50 ms: incompatible, both sides get the event, no data.
CaseResult deadlineIncompatiblePub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  bus::Writer<msg::VelocityCommand> writer(*participant, kDeadlineTopic, {.deadline = 200ms});
  std::optional<std::string> outcome;
  const std::string_view awaited = "ok";
  for (int i = 1; !(outcome = channel.check(awaited)) && Clock::now() < deadline; ++i) {
    (void)writer.write(command(i));
    std::this_thread::sleep_for(20ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  if (!waitUntil([&] { return writer.status().incompatible_qos >= 1; }, deadline)) {
    return failAndTell(channel,
                       "writer got no incompatible-QoS event: " + describe(writer.status()));
  }
  if (writer.status().matched != 0)
    return failAndTell(channel, "writer matched: " + describe(writer.status()));
  return finishPub(channel,
                   pass("offered 200 ms / requested 50 ms: incompatible-QoS event on the writer: " +
                        describe(writer.status())));
}

CaseResult deadlineIncompatibleSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  bus::Reader<msg::VelocityCommand> reader(*participant, kDeadlineTopic, {.deadline = 50ms});
  if (!waitUntil([&] { return reader.status().incompatible_qos >= 1; }, deadline)) {
    return failAndTell(channel, "no incompatible-QoS event: " + describe(reader.status()));
  }
  std::this_thread::sleep_for(300ms);  // the writer writes every 20 ms: nothing may arrive
  const auto s = reader.status();
  if (s.samples != 0 || s.matched != 0) {
    return failAndTell(channel, "incompatible deadlines yet data/match: " + describe(s));
  }
  channel.send("ok");
  return finishSub(channel, pass("incompatible-QoS event on the reader, no data: " + describe(s)),
                   deadline);
}

// both sides 100 ms; the writer stops writing: offered and requested deadline-missed fire.
constexpr auto kMissedTopic = bus::makeTopic<msg::VelocityCommand>(
    "conformance/deadline_missed",
    QosProfile{Reliability::kReliable, Durability::kVolatile, 1, std::chrono::milliseconds(100)});

CaseResult deadlineMissedPub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  bus::Writer<msg::VelocityCommand> writer(*participant, kMissedTopic);
  std::optional<std::string> outcome;
  const std::string_view awaited = "data";
  for (int i = 1; !(outcome = channel.check(awaited)) && Clock::now() < deadline; ++i) {
    (void)writer.write(command(i));
    std::this_thread::sleep_for(10ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  // stop writing, stay alive
  const auto missed_at_stop = writer.status().deadline_missed;
  if (!waitUntil([&] { return writer.status().deadline_missed > missed_at_stop; }, deadline)) {
    return failAndTell(
        channel, "writer: no offered-deadline-missed after stopping: " + describe(writer.status()));
  }
  if (auto why = channel.await("missed", deadline); !why.empty()) return fail(why);
  return finishPub(channel, pass("offered deadline missed after the writer stopped: " +
                                 describe(writer.status())));
}

CaseResult deadlineMissedSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  bus::Reader<msg::VelocityCommand> reader(*participant, kMissedTopic);
  if (!waitUntil([&] { return reader.status().samples >= 5; }, deadline)) {
    return failAndTell(channel, "no data: " + describe(reader.status()));
  }
  channel.send("data");
  // the writer stops once it has this note; misses counted from here on are the writer's silence
  const auto missed_before = reader.status().deadline_missed;
  if (!waitUntil([&] { return reader.status().deadline_missed > missed_before; }, deadline)) {
    return failAndTell(channel, "reader: no requested-deadline-missed after the writer stopped: " +
                                    describe(reader.status()));
  }
  channel.send("missed");
  return finishSub(
      channel,
      pass("requested deadline missed after the writer stopped: " + describe(reader.status())),
      deadline);
}

// ---- durability: a late joiner gets the last sample of a transient-local topic
// -------------------
CaseResult lateJoinerPub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  // the table's transient-local, keep-last-1 topic
  bus::Writer<msg::VelocityCommand> writer(*participant, bus::topics::kVelocityCommand);
  for (double vx : {0.25, 0.5, 0.75}) (void)writer.write(command(vx));
  // only now may the reader exist: everything it gets comes from the writer's durability
  channel.send("written");
  if (auto why = channel.await("ok", deadline); !why.empty()) return fail(why);
  return finishPub(channel,
                   pass("wrote 3 samples before the reader existed; the late joiner got the last"));
}

CaseResult lateJoinerSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  if (auto why = channel.await("written", deadline); !why.empty()) return fail(why);
  bus::Reader<msg::VelocityCommand> reader(*participant, bus::topics::kVelocityCommand);
  msg::VelocityCommand got{};
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  if (!reader.waitFor(got, left)) {
    return failAndTell(channel, "late joiner got nothing: " + describe(reader.status()));
  }
  if (got.vx != 0.75 || got.header.seq != 3) {
    return failAndTell(channel, "late joiner got vx=" + std::to_string(got.vx) +
                                    " seq=" + std::to_string(got.header.seq) +
                                    ", expected the last (0.75, 3)");
  }
  std::this_thread::sleep_for(200ms);
  // nothing older may follow (keep-last-1 durability). The last sample again is tolerated only
  // after a re-match (DDS resends history to a writer's new match), never otherwise.
  if (reader.takeLatest(got)) {
    const auto s = reader.status();
    const bool resent_after_rematch = got.header.seq == 3 && s.matched_total > 1;
    if (!resent_after_rematch) {
      return failAndTell(channel, "late joiner got more than the last sample: then seq " +
                                      std::to_string(got.header.seq) + " vx " +
                                      std::to_string(got.vx) + "; " + describe(s));
    }
    std::fprintf(stderr, "note: the last sample came again after a re-match: %s\n",
                 describe(s).c_str());
  }
  channel.send("ok");
  return finishSub(channel, pass("late joiner received exactly the last sample (seq 3)"), deadline);
}

// ---- domains are isolated --------------------------------------------------------------------
constexpr auto kDomainTopic = bus::makeTopic<msg::VelocityCommand>(
    "conformance/domain", QosProfile{Reliability::kReliable, Durability::kTransientLocal, 1,
                                     std::chrono::nanoseconds(0)});

CaseResult domainsPub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  bus::Writer<msg::VelocityCommand> writer(*participant, kDomainTopic);
  std::optional<std::string> outcome;
  const std::string_view awaited = "ok";
  for (int i = 1; !(outcome = channel.check(awaited)) && Clock::now() < deadline; ++i) {
    (void)writer.write(command(i));
    std::this_thread::sleep_for(20ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  if (writer.status().matched != 1) {
    return failAndTell(channel, "writer should match exactly the same-domain reader: " +
                                    describe(writer.status()));
  }
  return finishPub(
      channel, pass("domain " + std::to_string(o.domain) + " writer matched only its own domain"));
}

CaseResult domainsSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  auto other = open(o, 1, "conformance_other_domain");
  Channel channel(*participant, Role::kSub);
  bus::Reader<msg::VelocityCommand> same(*participant, kDomainTopic);
  bus::Reader<msg::VelocityCommand> isolated(*other, kDomainTopic);
  // control: the same-domain reader gets data, so silence on the other domain means something
  if (!waitUntil([&] { return same.status().samples >= 5; }, deadline)) {
    return failAndTell(channel, "same-domain reader got no data: " + describe(same.status()));
  }
  std::this_thread::sleep_for(500ms);
  const auto s = isolated.status();
  if (s.samples != 0 || s.matched != 0 || s.matched_total != 0) {
    return failAndTell(channel, "domain " + std::to_string(o.domain + 1) + " reader saw domain " +
                                    std::to_string(o.domain) + ": " + describe(s));
  }
  channel.send("ok");
  return finishSub(
      channel,
      pass("domain " + std::to_string(o.domain + 1) + " reader saw nothing while domain " +
           std::to_string(o.domain) + " got " + std::to_string(same.status().samples) + " samples"),
      deadline);
}

// ---- deleting a writer unmatches it ----------------------------------------------------------
constexpr auto kUnmatchTopic = bus::makeTopic<msg::VelocityCommand>(
    "conformance/unmatch",
    QosProfile{Reliability::kReliable, Durability::kVolatile, 1, std::chrono::nanoseconds(0)});

CaseResult unmatchPub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_pub");
  Channel channel(*participant, Role::kPub);
  auto writer = std::make_unique<bus::Writer<msg::VelocityCommand>>(*participant, kUnmatchTopic);
  std::optional<std::string> outcome;
  const std::string_view awaited = "data";
  for (int i = 1; !(outcome = channel.check(awaited)) && Clock::now() < deadline; ++i) {
    (void)writer->write(command(i));
    std::this_thread::sleep_for(20ms);
  }
  if (!outcome)
    return fail("timed out waiting for the other side's '" + std::string(awaited) + "'");
  if (!outcome->empty()) return fail(*outcome);
  if (writer->status().matched != 1)
    return failAndTell(channel, "writer not matched: " + describe(writer->status()));
  writer.reset();  // deletes the DDS writer; the participant stays
  channel.send("deleted");
  if (auto why = channel.await("unmatched", deadline); !why.empty()) return fail(why);
  return finishPub(channel, pass("deleted the writer; the reader reported the unmatch"));
}

CaseResult unmatchSub(const CaseOptions& o) {
  const auto deadline = Clock::now() + o.timeout;
  auto participant = open(o, 0, "conformance_sub");
  Channel channel(*participant, Role::kSub);
  bus::Reader<msg::VelocityCommand> reader(*participant, kUnmatchTopic);
  if (!waitUntil([&] { return reader.status().samples >= 3 && reader.status().matched == 1; },
                 deadline)) {
    return failAndTell(channel, "no data from a matched writer: " + describe(reader.status()));
  }
  channel.send("data");
  if (auto why = channel.await("deleted", deadline); !why.empty()) return fail(why);
  if (!waitUntil(
          [&] { return reader.status().matched == 0 && reader.status().unmatched_total >= 1; },
          deadline)) {
    return failAndTell(channel, "writer deleted but still matched: " + describe(reader.status()));
  }
  channel.send("unmatched");
  return finishSub(channel,
                   pass("writer deletion unmatched the reader: " + describe(reader.status())),
                   deadline);
}

constexpr std::array<Case, 7> kCases{{
    {"fields", "every field of every message type arrives intact (two patterns)", fieldsPub,
     fieldsSub, 1},
    {"deadline_compatible", "offered 100 ms <= requested 200 ms deadline: data flows",
     deadlineCompatiblePub, deadlineCompatibleSub, 1},
    {"deadline_incompatible",
     "offered 200 ms > requested 50 ms: incompatible-QoS on both sides, no data",
     deadlineIncompatiblePub, deadlineIncompatibleSub, 1},
    {"deadline_missed", "a writer that stops: deadline-missed on both sides", deadlineMissedPub,
     deadlineMissedSub, 1},
    {"late_joiner", "a late joiner gets the last sample of a transient-local topic", lateJoinerPub,
     lateJoinerSub, 1},
    {"domains", "a reader on another domain sees nothing", domainsPub, domainsSub, 2},
    {"unmatch", "deleting a writer unmatches it on the reader", unmatchPub, unmatchSub, 1},
}};

}  // namespace

std::span<const Case> allCases() { return kCases; }

const Case* findCase(std::string_view name) {
  for (const auto& c : kCases) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

CaseResult runInOneProcess(const Case& c, const CaseOptions& pub_options,
                           const CaseOptions& sub_options) {
  CaseResult pub_result, sub_result;
  auto guard = [](CaseFunction f, const CaseOptions& o, CaseResult& out) {
    try {
      out = f(o);
    } catch (const std::exception& e) {
      out = fail(std::string("exception: ") + e.what());
    }
  };
  std::thread sub([&] { guard(c.sub, sub_options, sub_result); });
  std::thread pub([&] { guard(c.pub, pub_options, pub_result); });
  pub.join();
  sub.join();
  return {pub_result.ok && sub_result.ok,
          "pub: " + pub_result.message + " | sub: " + sub_result.message};
}

}  // namespace stride::conformance
