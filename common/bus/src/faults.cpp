#include "stride/bus/faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stride::bus {

std::string_view toString(FaultSide side) {
  return side == FaultSide::kReader ? "reader" : "writer";
}
std::string_view toString(FaultClock clock) { return clock == FaultClock::kSim ? "sim" : "wall"; }

std::uint64_t faultNameHash(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, 64 bit
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

namespace {

// SplitMix64's finaliser (Steele, Lea and Flood 2014): a bijective mix with good avalanche, used
// here as a counter-based generator: draw = mix(key, index, draw id).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// the draws of one sample
enum Draw : std::uint32_t {
  kChain = 0,
  kLoss,
  kBurstLoss,
  kDuplicate,
  kJitter0,
  kReorder0,
  kJitter1,
  kReorder1
};

constexpr int kMaxChainSteps = 64;  // beyond this many skipped indices the chain has mixed

}  // namespace

FaultModel::FaultModel(const LinkFaultSpec& spec)
    : spec_(spec),
      key_(mix(spec.seed ^
               mix(faultNameHash(spec.topic) + static_cast<std::uint64_t>(spec.side)))) {}

double FaultModel::uniform(std::uint64_t index, std::uint32_t draw) const {
  const std::uint64_t bits = mix(key_ ^ mix(index * 8 + draw));
  return static_cast<double>(bits >> 11) * 0x1.0p-53;  // 53 random bits in [0, 1)
}

FaultDecision FaultModel::decide(std::uint64_t index) {
  FaultDecision d;
  if (spec_.burst.enabled) {
    // step the chain once per index passed since the last sample (the samples in between, if
    // any, were lost before the layer and still met the link)
    std::uint64_t first = index;
    if (last_index_ != 0 && index > last_index_) {
      first = std::max<std::uint64_t>(last_index_ + 1,
                                      index >= kMaxChainSteps ? index - kMaxChainSteps + 1 : 1);
    }
    for (std::uint64_t j = first; j <= index; ++j) {
      const double u = uniform(j, kChain);
      if (!bad_ && u < spec_.burst.p_good_bad) {
        bad_ = true;
        if (j == index) d.burst_entry = true;
      } else if (bad_ && u < spec_.burst.p_bad_good) {
        bad_ = false;
      }
    }
    d.bad_state = bad_;
    const double loss_here = bad_ ? spec_.burst.loss_bad : spec_.burst.loss_good;
    if (uniform(index, kBurstLoss) < loss_here) d.drop = FaultDecision::Drop::kBurst;
  }
  last_index_ = index;
  if (d.drop == FaultDecision::Drop::kNone && uniform(index, kLoss) < spec_.loss) {
    d.drop = FaultDecision::Drop::kLoss;
  }
  if (d.drop != FaultDecision::Drop::kNone) return d;
  d.copies = uniform(index, kDuplicate) < spec_.duplicate ? 2 : 1;
  for (int c = 0; c < d.copies; ++c) {
    std::int64_t delay = spec_.delay_ns;
    if (spec_.jitter_ns > 0) {
      const double u = uniform(index, c == 0 ? kJitter0 : kJitter1);
      delay += static_cast<std::int64_t>(
          std::llround((2.0 * u - 1.0) * static_cast<double>(spec_.jitter_ns)));
    }
    if (uniform(index, c == 0 ? kReorder0 : kReorder1) < spec_.reorder) {
      delay += spec_.reorder_extra_ns;
      d.reordered[c] = true;
    }
    d.delay_ns[c] = std::max<std::int64_t>(delay, 0);
  }
  return d;
}

namespace {
void appendField(std::string& out, const char* name, std::uint64_t v, bool first = false) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s\"%s\":%llu", first ? "" : ",", name,
                static_cast<unsigned long long>(v));
  out += buf;
}
void appendDouble(std::string& out, const char* name, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), ",\"%s\":%.17g", name, v);
  out += buf;
}
std::string ms(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g ms", static_cast<double>(ns) * 1e-6);
  return buf;
}
std::string percent(double p) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g %%", p * 100.0);
  return buf;
}
}  // namespace

void appendJson(std::string& out, const FaultCounters& c) {
  out += '{';
  appendField(out, "offered", c.offered, true);
  appendField(out, "delivered", c.delivered);
  appendField(out, "dropped_loss", c.dropped_loss);
  appendField(out, "dropped_burst", c.dropped_burst);
  appendField(out, "dropped_overflow", c.dropped_overflow);
  appendField(out, "duplicated", c.duplicated);
  appendField(out, "reordered", c.reordered);
  appendField(out, "out_of_order", c.out_of_order);
  appendField(out, "burst_entries", c.burst_entries);
  appendField(out, "bad_state", c.bad_state);
  appendField(out, "pending", c.pending);
  appendField(out, "max_pending", c.max_pending);
  appendDouble(out, "delay_mean_ms",
               c.delivered
                   ? static_cast<double>(c.delay_total_ns) * 1e-6 / static_cast<double>(c.delivered)
                   : 0.0);
  appendDouble(out, "delay_max_ms", static_cast<double>(c.delay_max_ns) * 1e-6);
  out += '}';
}

void appendJson(std::string& out, const LinkFaultSpec& s) {
  out += "{\"topic\":\"";
  out += s.topic;  // table names: no characters that need escaping
  out += "\",\"side\":\"";
  out += toString(s.side);
  out += "\",\"clock\":\"";
  out += toString(s.clock);
  out += '"';
  appendDouble(out, "delay_ms", static_cast<double>(s.delay_ns) * 1e-6);
  appendDouble(out, "jitter_ms", static_cast<double>(s.jitter_ns) * 1e-6);
  appendDouble(out, "loss", s.loss);
  if (s.burst.enabled) {
    appendDouble(out, "burst_p_good_bad", s.burst.p_good_bad);
    appendDouble(out, "burst_p_bad_good", s.burst.p_bad_good);
    appendDouble(out, "burst_loss_good", s.burst.loss_good);
    appendDouble(out, "burst_loss_bad", s.burst.loss_bad);
  }
  appendDouble(out, "duplicate", s.duplicate);
  appendDouble(out, "reorder", s.reorder);
  appendDouble(out, "reorder_extra_ms", static_cast<double>(s.reorder_extra_ns) * 1e-6);
  appendField(out, "seed", s.seed);
  appendField(out, "queue", s.queue);
  out += '}';
}

std::string LinkFaultSpec::describe() const {
  std::string out = topic + " at " + std::string(toString(side));
  if (!service.empty()) out += " of " + service;
  out += " (" + std::string(toString(clock)) + " clock):";
  std::string parts;
  auto add = [&](const std::string& p) { parts += (parts.empty() ? " " : ", ") + p; };
  if (delay_ns > 0) add("delay " + ms(delay_ns));
  if (jitter_ns > 0) add("jitter ±" + ms(jitter_ns));
  if (loss > 0.0) add("loss " + percent(loss));
  if (burst.enabled) {
    char buf[160];
    std::snprintf(
        buf, sizeof(buf),
        "bursty loss (Gilbert–Elliott p %g, r %g, loss %g/%g: mean %g %%, mean bad run %g)",
        burst.p_good_bad, burst.p_bad_good, burst.loss_good, burst.loss_bad,
        burst.meanLoss() * 100.0, burst.p_bad_good > 0 ? 1.0 / burst.p_bad_good : INFINITY);
    add(buf);
  }
  if (duplicate > 0.0) add("duplicate " + percent(duplicate));
  if (reorder > 0.0) add("reorder " + percent(reorder) + " by +" + ms(reorder_extra_ns));
  if (parts.empty()) parts = " none";
  char tail[48];
  std::snprintf(tail, sizeof(tail), "; seed %llu", static_cast<unsigned long long>(seed));
  return out + parts + tail;
}

namespace detail {

void FaultReleaseThread::start(std::mutex& mutex, std::function<std::optional<std::int64_t>()> next,
                               std::function<void(std::int64_t)> release) {
  mutex_ = &mutex;
  thread_ = std::thread([this, next = std::move(next), release = std::move(release)] {
    std::unique_lock lock(*mutex_);
    while (!stop_) {
      const std::optional<std::int64_t> due = next();
      const std::int64_t now = monotonicNowNs();
      if (!due) {
        cv_.wait(lock);
        continue;
      }
      if (*due > now) {
        cv_.wait_for(lock, std::chrono::nanoseconds(*due - now));
        continue;
      }
      lock.unlock();
      release(monotonicNowNs());
      lock.lock();
    }
  });
}

void FaultReleaseThread::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(*mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

}  // namespace detail
}  // namespace stride::bus
