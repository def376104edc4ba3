#include "stride/app/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace stride::app {

struct ConfigNode::Shared {
  std::string file;
  YAML::Node root;
  std::set<std::string> consumed;  // dotted paths of every key that was looked up
};

namespace {

// An error is one line (house rule): control characters of the file or of yaml-cpp's own message
// (e.g. the newline in "unknown escape character: \n", found by tests/fuzz) are escaped.
std::string oneLine(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

[[noreturn]] void throwAt(const std::string& file, const YAML::Node* node, const std::string& key,
                          const std::string& why, bool with_value = true) {
  std::ostringstream os;
  os << file;
  if (node && node->IsDefined() && node->Mark().line >= 0) os << ":" << node->Mark().line + 1;
  os << ": " << (key.empty() ? "<top level>" : key);
  if (with_value && node && node->IsDefined()) {
    const std::string value = show(*node);
    if (!value.empty()) os << " = '" << value << "'";
  }
  os << ": " << why;
  throw ConfigError(oneLine(os.str()));
}

std::string describe(const Bounds& b) {
  std::ostringstream os;
  const bool no_high = b.high >= 1e299, no_low = b.low <= -1e299;
  if (no_high && !no_low) {
    os << (b.open_low ? "> " : ">= ") << b.low;
  } else if (no_low && !no_high) {
    os << "<= " << b.high;
  } else {
    os << (b.open_low ? "(" : "[") << b.low << ", " << b.high << "]";
  }
  return os.str();
}

bool within(double v, const Bounds& b) {
  return v <= b.high && (b.open_low ? v > b.low : v >= b.low);
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<Shared> shared, std::shared_ptr<const YAML::Node> node,
                       std::string path)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return shared_->file; }

std::string ConfigNode::keyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ConfigNode::find(std::string_view key, YAML::Node& out) const {
  shared_->consumed.insert(keyPath(key));
  if (!node_ || !node_->IsMap()) return false;
  const YAML::Node n = (*node_)[std::string(key)];
  if (!n.IsDefined() || n.IsNull()) return false;
  out.reset(n);
  return true;
}

void ConfigNode::fail(std::string_view key, const std::string& why) const {
  YAML::Node n;
  if (node_ && node_->IsMap()) {
    const YAML::Node v = (*node_)[std::string(key)];
    if (v.IsDefined()) n.reset(v);
  }
  throwAt(shared_->file, n.IsDefined() ? &n : node_.get(), keyPath(key), why);
}

namespace {
void consumeAll(const YAML::Node& node, const std::string& path, std::set<std::string>& consumed) {
  consumed.insert(path);
  if (node.IsMap()) {
    for (const auto& kv : node) consumeAll(kv.second, path + "." + kv.first.Scalar(), consumed);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      consumeAll(node[i], path + "[" + std::to_string(i) + "]", consumed);
  }
}
}  // namespace

void ConfigNode::ignore(std::string_view key) const {
  YAML::Node n;
  if (find(key, n)) consumeAll(n, keyPath(key), shared_->consumed);
}

bool ConfigNode::has(std::string_view key) const {
  YAML::Node n;
  return find(key, n);
}

ConfigNode ConfigNode::child(std::string_view key) const {
  YAML::Node n;
  if (!find(key, n)) return ConfigNode(shared_, nullptr, keyPath(key));
  if (!n.IsMap()) throwAt(shared_->file, &n, keyPath(key), "expected a mapping");
  return ConfigNode(shared_, std::make_shared<const YAML::Node>(n), keyPath(key));
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_ || !node_->IsMap()) return out;
  for (const auto& kv : *node_) out.push_back(kv.first.Scalar());
  return out;
}

std::vector<ConfigNode> ConfigNode::list(std::string_view key) const {
  std::vector<ConfigNode> out;
  YAML::Node n;
  if (!find(key, n)) return out;
  if (!n.IsSequence()) throwAt(shared_->file, &n, keyPath(key), "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string p = keyPath(key) + "[" + std::to_string(i) + "]";
    if (!e.IsMap()) throwAt(shared_->file, &e, p, "expected a mapping");
    shared_->consumed.insert(p);
    out.push_back(ConfigNode(shared_, std::make_shared<const YAML::Node>(e), p));
  }
  return out;
}

namespace {
double number(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throwAt(file, &n, key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throwAt(file, &n, key, "not a number");
  }
  if (!std::isfinite(v)) throwAt(file, &n, key, "not a finite number");
  return v;
}
}  // namespace

void ConfigNode::read(std::string_view key, double& out, Bounds bounds) const {
  YAML::Node n;
  if (!find(key, n)) return;
  const double v = number(shared_->file, n, keyPath(key));
  if (!within(v, bounds))
    throwAt(shared_->file, &n, keyPath(key), "out of range, expected " + describe(bounds));
  out = v;
}

void ConfigNode::read(std::string_view key, int& out, int low, int high) const {
  YAML::Node n;
  if (!find(key, n)) return;
  const double v = number(shared_->file, n, keyPath(key));
  if (v != std::floor(v) || v < low || v > high)
    throwAt(shared_->file, &n, keyPath(key),
            "expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  out = static_cast<int>(v);
}

void ConfigNode::read(std::string_view key, std::uint64_t& out) const {
  YAML::Node n;
  if (!find(key, n)) return;
  if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-')
    throwAt(shared_->file, &n, keyPath(key), "expected a non-negative integer");
  try {
    out = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    throwAt(shared_->file, &n, keyPath(key), "expected a non-negative integer");
  }
}

void ConfigNode::read(std::string_view key, bool& out) const {
  YAML::Node n;
  if (!find(key, n)) return;
  if (n.IsScalar() && n.Scalar() == "true") {
    out = true;
  } else if (n.IsScalar() && n.Scalar() == "false") {
    out = false;
  } else {
    throwAt(shared_->file, &n, keyPath(key), "expected true or false");
  }
}

void ConfigNode::read(std::string_view key, std::string& out) const {
  YAML::Node n;
  if (!find(key, n)) return;
  if (!n.IsScalar()) throwAt(shared_->file, &n, keyPath(key), "expected a string");
  out = n.Scalar();
}

void ConfigNode::read(std::string_view key, std::vector<std::string>& out) const {
  YAML::Node n;
  if (!find(key, n)) return;
  if (!n.IsSequence()) throwAt(shared_->file, &n, keyPath(key), "expected a list of strings");
  std::vector<std::string> values;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      throwAt(shared_->file, &n, keyPath(key) + "[" + std::to_string(i) + "]", "expected a string");
    values.push_back(n[i].Scalar());
  }
  out = std::move(values);
}

bool ConfigNode::readNumbers(std::string_view key, int count, std::vector<double>& out,
                             Bounds bounds) const {
  YAML::Node n;
  if (!find(key, n)) return false;
  const std::string k = keyPath(key);
  if (!n.IsSequence() || (count >= 0 && static_cast<int>(n.size()) != count))
    throwAt(shared_->file, &n, k,
            count >= 0 ? "expected a list of " + std::to_string(count) + " numbers"
                       : "expected a list of numbers");
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ki = k + "[" + std::to_string(i) + "]";
    const YAML::Node e = n[i];
    const double v = number(shared_->file, e, ki);
    if (!within(v, bounds))
      throwAt(shared_->file, &e, ki, "out of range, expected " + describe(bounds));
    out.push_back(v);
  }
  return true;
}

void ConfigNode::read(std::string_view key, std::vector<double>& out, int count,
                      Bounds bounds) const {
  std::vector<double> values;
  if (readNumbers(key, count, values, bounds)) out = std::move(values);
}

bool ConfigNode::readEnumName(std::string_view key, std::string& out) const {
  YAML::Node n;
  if (!find(key, n)) return false;
  if (!n.IsScalar()) throwAt(shared_->file, &n, keyPath(key), "expected a name");
  out = n.Scalar();
  return true;
}

ConfigFile::ConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  open(text.str(), path);
}

ConfigFile ConfigFile::fromString(const std::string& text, const std::string& name) {
  ConfigFile f;
  f.open(text, name);
  return f;
}

void ConfigFile::open(const std::string& text, const std::string& name) {
  shared_ = std::make_shared<ConfigNode::Shared>();
  shared_->file = name;
  try {
    shared_->root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(
        oneLine(name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML (" + e.msg + ")"));
  }
  if (shared_->root.IsNull()) shared_->root = YAML::Node(YAML::NodeType::Map);
  if (!shared_->root.IsMap()) throwAt(name, &shared_->root, "", "expected a mapping of keys");
}

ConfigNode ConfigFile::root() const {
  return ConfigNode(shared_, std::make_shared<const YAML::Node>(shared_->root), "");
}

const std::string& ConfigFile::path() const { return shared_->file; }

namespace {
void findUnread(const std::string& file, const YAML::Node& node, const std::string& path,
                const std::set<std::string>& consumed) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string p = path.empty() ? key : path + "." + key;
      if (!consumed.count(p)) {
        // the keys this level does know: those read under the same parent
        std::string known;
        const std::string prefix = path.empty() ? "" : path + ".";
        for (const std::string& c : consumed) {
          if (c.compare(0, prefix.size(), prefix) != 0) continue;
          const std::string rest = c.substr(prefix.size());
          if (rest.empty() || rest.find('.') != std::string::npos ||
              rest.find('[') != std::string::npos)
            continue;
          known += (known.empty() ? "" : ", ") + rest;
        }
        const YAML::Node k = kv.first;
        throwAt(file, &k, p, "unknown key" + (known.empty() ? "" : " (known: " + known + ")"),
                /*with_value=*/false);
      }
      findUnread(file, kv.second, p, consumed);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      // a list entry that was read as a map is checked inside; a list of scalars is a value
      if (consumed.count(p)) findUnread(file, node[i], p, consumed);
    }
  }
}
}  // namespace

void ConfigFile::finish() const { findUnread(shared_->file, shared_->root, "", shared_->consumed); }

}  // namespace stride::app
