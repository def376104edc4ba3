#include "stride/bus/fault_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace stride::bus {

const LinkFaultSpec* LinkFaultSet::find(std::string_view topic, FaultSide side,
                                        std::string_view service) const {
  const LinkFaultSpec* any = nullptr;
  for (const LinkFaultSpec& s : specs) {
    if (s.topic != topic || s.side != side) continue;
    if (!s.service.empty() && s.service == service) return &s;
    if (s.service.empty()) any = &s;
  }
  return any;
}

void LinkFaultSet::merge(const LinkFaultSet& other) {
  for (const LinkFaultSpec& o : other.specs) {
    bool replaced = false;
    for (LinkFaultSpec& s : specs) {
      if (s.topic == o.topic && s.side == o.side && s.service == o.service) {
        s = o;
        replaced = true;
      }
    }
    if (!replaced) specs.push_back(o);
  }
}

namespace {

// Walks the YAML with the source name and the dotted key path, so that every error names both
// (the same form as the scenario reader's: "source:line: key = 'value': why").
class Walker {
 public:
  explicit Walker(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& why) const {
    std::ostringstream os;
    os << source_;
    if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
    os << ": " << key;
    if (node.IsDefined() && node.IsScalar()) os << " = '" << node.Scalar() << "'";
    os << ": " << why;
    throw FaultConfigError(os.str());
  }

  // An error about a key itself: its line, no value.
  [[noreturn]] void failKey(const YAML::Node& key_node, const std::string& key,
                            const std::string& why) const {
    std::ostringstream os;
    os << source_;
    if (key_node.IsDefined() && key_node.Mark().line >= 0) os << ":" << key_node.Mark().line + 1;
    os << ": " << key << ": " << why;
    throw FaultConfigError(os.str());
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  void checkKeys(const YAML::Node& node, const std::string& path,
                 const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        failKey(kv.first, join(path, k), "unknown key (allowed: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v))
      fail(node, key, "expected a number");
    return v;
  }

  double probability(const YAML::Node& node, const std::string& key) const {
    const double p = number(node, key);
    if (p < 0.0 || p > 1.0) fail(node, key, "expected a probability in [0, 1]");
    return p;
  }

  // milliseconds in [0, 10000] -> ns
  std::int64_t milliseconds(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v < 0.0 || v > 10'000.0) fail(node, key, "expected milliseconds in [0, 10000]");
    return static_cast<std::int64_t>(std::llround(v * 1e6));
  }

  std::uint64_t unsignedInt(const YAML::Node& node, const std::string& key, std::uint64_t lo,
                            std::uint64_t hi) const {
    if (!node.IsScalar()) fail(node, key, "expected an integer");
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno != 0 ||
        v < lo || v > hi)
      fail(node, key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

  std::string word(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a word");
    return node.Scalar();
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

void parseBurst(const Walker& w, const YAML::Node& node, const std::string& path,
                GilbertElliott& ge) {
  w.checkKeys(node, path, {"p_good_bad", "p_bad_good", "loss_good", "loss_bad", "loss", "length"});
  const bool simple = node["loss"].IsDefined() || node["length"].IsDefined();
  const bool full = node["p_good_bad"].IsDefined() || node["p_bad_good"].IsDefined() ||
                    node["loss_good"].IsDefined() || node["loss_bad"].IsDefined();
  if (simple && full)
    w.fail(node, path,
           "give either {loss, length} (Gilbert model) or {p_good_bad, p_bad_good, loss_good, "
           "loss_bad}, not both");
  ge.enabled = true;
  if (simple) {
    if (!node["loss"].IsDefined() || !node["length"].IsDefined())
      w.fail(node, path, "the Gilbert form needs both loss and length");
    const double loss = w.probability(node["loss"], Walker::join(path, "loss"));
    const double length = w.number(node["length"], Walker::join(path, "length"));
    if (length < 1.0)
      w.fail(node["length"], Walker::join(path, "length"),
             "expected a mean burst length >= 1 (samples)");
    if (loss >= 1.0)
      w.fail(node["loss"], Walker::join(path, "loss"), "expected a mean loss below 1");
    // stationary P(bad) = p / (p + r) = loss with r = 1 / length
    ge.p_bad_good = 1.0 / length;
    ge.p_good_bad = loss * ge.p_bad_good / (1.0 - loss);
    if (ge.p_good_bad > 1.0)
      w.fail(node["loss"], Walker::join(path, "loss"),
             "too high for this burst length (needs P(good -> bad) = loss / (length (1 - loss)) <= "
             "1)");
    ge.loss_good = 0.0;
    ge.loss_bad = 1.0;
    return;
  }
  if (node["p_good_bad"].IsDefined())
    ge.p_good_bad = w.probability(node["p_good_bad"], Walker::join(path, "p_good_bad"));
  if (node["p_bad_good"].IsDefined())
    ge.p_bad_good = w.probability(node["p_bad_good"], Walker::join(path, "p_bad_good"));
  if (node["loss_good"].IsDefined())
    ge.loss_good = w.probability(node["loss_good"], Walker::join(path, "loss_good"));
  if (node["loss_bad"].IsDefined())
    ge.loss_bad = w.probability(node["loss_bad"], Walker::join(path, "loss_bad"));
}

LinkFaultSpec parseSpec(const Walker& w, const YAML::Node& node, const std::string& path,
                        const std::string& topic, std::uint64_t default_seed, bool lockstep) {
  w.checkKeys(node, path,
              {"at", "service", "clock", "delay_ms", "jitter_ms", "loss", "burst", "duplicate",
               "reorder", "queue", "seed"});
  LinkFaultSpec s;
  s.topic = topic;
  s.seed = default_seed;
  s.clock = lockstep ? FaultClock::kSim : FaultClock::kWall;
  s.source = w.source();
  if (node.Mark().line >= 0) s.source += ":" + std::to_string(node.Mark().line + 1);
  if (node["at"].IsDefined()) {
    const std::string at = w.word(node["at"], Walker::join(path, "at"));
    if (at == "reader") {
      s.side = FaultSide::kReader;
    } else if (at == "writer") {
      s.side = FaultSide::kWriter;
    } else {
      w.fail(node["at"], Walker::join(path, "at"), "expected reader or writer");
    }
  }
  if (node["service"].IsDefined()) {
    s.service = w.word(node["service"], Walker::join(path, "service"));
    bool ok =
        !s.service.empty() && s.service.size() <= 32 && s.service[0] >= 'a' && s.service[0] <= 'z';
    for (const char c : s.service)
      ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_');
    if (!ok)
      w.fail(node["service"], Walker::join(path, "service"),
             "expected a service name (lowercase letters, digits, '-' and '_')");
  }
  if (node["clock"].IsDefined()) {
    const std::string c = w.word(node["clock"], Walker::join(path, "clock"));
    if (c == "sim") {
      s.clock = FaultClock::kSim;
    } else if (c == "wall") {
      s.clock = FaultClock::kWall;
    } else if (c != "auto") {
      w.fail(node["clock"], Walker::join(path, "clock"), "expected auto, sim or wall");
    }
  }
  if (node["delay_ms"].IsDefined())
    s.delay_ns = w.milliseconds(node["delay_ms"], Walker::join(path, "delay_ms"));
  if (node["jitter_ms"].IsDefined())
    s.jitter_ns = w.milliseconds(node["jitter_ms"], Walker::join(path, "jitter_ms"));
  if (node["loss"].IsDefined()) s.loss = w.probability(node["loss"], Walker::join(path, "loss"));
  if (node["burst"].IsDefined()) parseBurst(w, node["burst"], Walker::join(path, "burst"), s.burst);
  if (node["duplicate"].IsDefined())
    s.duplicate = w.probability(node["duplicate"], Walker::join(path, "duplicate"));
  if (node["reorder"].IsDefined()) {
    const std::string rp = Walker::join(path, "reorder");
    const YAML::Node r = node["reorder"];
    w.checkKeys(r, rp, {"probability", "extra_ms"});
    if (!r["probability"].IsDefined()) w.fail(r, rp, "needs probability");
    s.reorder = w.probability(r["probability"], Walker::join(rp, "probability"));
    if (r["extra_ms"].IsDefined()) {
      s.reorder_extra_ns = w.milliseconds(r["extra_ms"], Walker::join(rp, "extra_ms"));
      if (s.reorder_extra_ns <= 0)
        w.fail(r["extra_ms"], Walker::join(rp, "extra_ms"), "expected a positive hold");
    }
  }
  if (node["queue"].IsDefined())
    s.queue = static_cast<std::uint32_t>(
        w.unsignedInt(node["queue"], Walker::join(path, "queue"), 1, 4096));
  if (node["seed"].IsDefined())
    s.seed = w.unsignedInt(node["seed"], Walker::join(path, "seed"), 0,
                           std::numeric_limits<std::uint64_t>::max());
  return s;
}

std::string knownTopics() {
  std::string list;
  for (const auto& t : topics::kAll) list += (list.empty() ? "" : ", ") + std::string(t.name);
  return list;
}

YAML::Node loadYaml(std::string_view text, const std::string& source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw FaultConfigError(source + ":" + std::to_string(e.mark.line + 1) +
                           ": not valid YAML: " + e.msg);
  }
}

}  // namespace

LinkFaultSet parseLinkFaults(std::string_view yaml_text, const std::string& source,
                             const std::string& key_prefix, bool lockstep) {
  const Walker w(source);
  const YAML::Node root = loadYaml(yaml_text, source);
  LinkFaultSet set;
  if (!root.IsDefined() || root.IsNull()) return set;
  if (!key_prefix.empty() && !root.IsMap()) return set;  // not a scenario: its own reader complains
  // (copies, not assignments: assigning a yaml-cpp Node rebinds the node it refers to)
  const YAML::Node section = key_prefix.empty() ? root : root[key_prefix];
  if (!section.IsDefined() || section.IsNull()) return set;
  const std::string& path = key_prefix;
  if (!section.IsMap())
    w.fail(section, path.empty() ? "<faults>" : path,
           "expected a mapping of topic names to faults, e.g. 'stride/locomotion_plan: {delay_ms: "
           "20}'");
  std::uint64_t seed = 1;
  if (section["seed"].IsDefined())
    seed = w.unsignedInt(section["seed"], Walker::join(path, "seed"), 0,
                         std::numeric_limits<std::uint64_t>::max());
  for (const auto& kv : section) {
    const std::string topic = kv.first.as<std::string>();
    if (topic == "seed") continue;
    const std::string tpath = Walker::join(path, topic);
    if (!topics::find(topic))
      w.failKey(kv.first, tpath,
                "unknown topic (not in stride/bus/topics.hpp; known: " + knownTopics() + ")");
    auto add = [&](const LinkFaultSpec& s) {
      for (const LinkFaultSpec& o : set.specs) {
        if (o.topic == s.topic && o.side == s.side && o.service == s.service)
          w.fail(kv.second, tpath,
                 "two specs for the same side (" + std::string(toString(s.side)) + ") and service");
      }
      set.specs.push_back(s);
    };
    if (kv.second.IsSequence()) {
      for (std::size_t i = 0; i < kv.second.size(); ++i)
        add(parseSpec(w, kv.second[i], tpath + "[" + std::to_string(i) + "]", topic, seed,
                      lockstep));
    } else {
      add(parseSpec(w, kv.second, tpath, topic, seed, lockstep));
    }
  }
  return set;
}

bool scenarioIsLockstep(std::string_view yaml_text, const std::string& source) {
  const Walker w(source);
  const YAML::Node root = loadYaml(yaml_text, source);
  if (!root.IsMap() || !root["mode"].IsDefined()) return true;
  const std::string mode = w.word(root["mode"], "mode");
  if (mode == "lockstep") return true;
  if (mode == "realtime") return false;
  w.fail(root["mode"], "mode", "expected lockstep or realtime");
}

namespace {
// --name VALUE or --name=VALUE, every occurrence
std::vector<std::string> options(int argc, const char* const* argv, std::string_view name) {
  std::vector<std::string> out;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (a == name) {
      if (i + 1 >= argc) throw FaultConfigError(std::string(name) + ": missing value");
      out.emplace_back(argv[++i]);
    } else if (a.size() > name.size() && a.substr(0, name.size()) == name &&
               a[name.size()] == '=') {
      out.emplace_back(a.substr(name.size() + 1));
    }
  }
  return out;
}
}  // namespace

LinkFaultSet loadLinkFaults(int argc, const char* const* argv) {
  std::string scenario_path;
  if (const auto s = options(argc, argv, "--scenario"); !s.empty()) {
    scenario_path = s.back();
  } else if (const char* env = std::getenv("STRIDE_SCENARIO"); env && *env) {
    scenario_path = env;
  }
  std::string scenario_text;
  if (!scenario_path.empty()) {
    std::ifstream in(scenario_path);
    if (!in) throw FaultConfigError(scenario_path + ": cannot open scenario file");
    std::ostringstream os;
    os << in.rdbuf();
    scenario_text = os.str();
  }
  bool lockstep = scenario_text.empty() ? true : scenarioIsLockstep(scenario_text, scenario_path);
  if (const auto m = options(argc, argv, "--mode"); !m.empty()) {
    if (m.back() == "lockstep") {
      lockstep = true;
    } else if (m.back() == "realtime") {
      lockstep = false;
    } else {
      throw FaultConfigError("--mode = '" + m.back() + "': expected lockstep or realtime");
    }
  }
  LinkFaultSet set;
  if (!scenario_text.empty())
    set = parseLinkFaults(scenario_text, scenario_path, "link_faults", lockstep);
  std::vector<std::string> lines = options(argc, argv, "--faults");
  std::string source = "--faults";
  if (lines.empty()) {
    if (const char* env = std::getenv("STRIDE_LINK_FAULTS"); env && *env) {
      lines.emplace_back(env);
      source = "$STRIDE_LINK_FAULTS";
    }
  }
  if (!lines.empty()) {
    std::string text;
    for (const std::string& l : lines) text += l + "\n";
    set.merge(parseLinkFaults(text, source, "", lockstep));
  }
  return set;
}

std::string faultReportJson(std::string_view service, const std::vector<FaultReportEntry>& links) {
  std::string out = "{\"service\":\"";
  out += service;
  out += "\",\"links\":[";
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (i) out += ',';
    out += "{\"spec\":";
    if (links[i].spec) {
      appendJson(out, *links[i].spec);
    } else {
      out += "null";
    }
    out += ",\"counters\":";
    appendJson(out, links[i].counters);
    out += '}';
  }
  out += "]}";
  return out;
}

std::string writeFaultReport(std::string_view service, const std::vector<FaultReportEntry>& links,
                             std::string dir) {
  if (links.empty()) return {};
  if (dir.empty()) {
    const char* env = std::getenv("STRIDE_LOG_DIR");
    if (!env || !*env) return {};
    dir = env;
  }
  const std::string path = dir + "/faults-" + std::string(service) + ".json";
  std::ofstream out(path);
  if (!out) return {};
  out << faultReportJson(service, links) << "\n";
  return out ? path : std::string();
}

}  // namespace stride::bus
