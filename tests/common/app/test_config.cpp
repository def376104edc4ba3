// The one YAML reader (stride/app/config.hpp): values are typed and bounded where they are read,
// every error is one line naming file, line, key and value, and a key nothing read is an error.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "stride/app/cli.hpp"
#include "stride/app/config.hpp"
#include "stride/app/exit_codes.hpp"

namespace {

using stride::app::Bounds;
using stride::app::ConfigError;
using stride::app::ConfigFile;

std::string errorOf(const std::string& text, const std::function<void(const ConfigFile&)>& read) {
  try {
    const ConfigFile f = ConfigFile::fromString(text, "cfg.yaml");
    read(f);
    f.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsTypedValuesAndLeavesAbsentKeysAtTheirDefaults) {
  const ConfigFile f = ConfigFile::fromString(
      "a: 1.5\nn: 3\nflag: true\nname: hello\nv: [1, 2, 3]\nsub: {x: -2}\n"
      "items:\n  - {t: 1}\n  - {t: 2}\nmode: fast\n",
      "cfg.yaml");
  const auto r = f.root();
  double a = 0, missing = 7, x = 0;
  int n = 0;
  bool flag = false;
  std::string name;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  r.read("a", a);
  r.read("missing", missing);
  r.read("n", n, 0, 10);
  r.read("flag", flag);
  r.read("name", name);
  r.read("v", v);
  r.child("sub").read("x", x);
  std::vector<double> ts;
  for (const auto& item : r.list("items")) {
    double t = 0;
    item.read("t", t);
    ts.push_back(t);
  }
  enum class Mode { kSlow, kFast } mode = Mode::kSlow;
  r.readEnum("mode", mode, {{"slow", Mode::kSlow}, {"fast", Mode::kFast}});
  EXPECT_NO_THROW(f.finish());
  EXPECT_EQ(a, 1.5);
  EXPECT_EQ(missing, 7);
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(flag);
  EXPECT_EQ(name, "hello");
  EXPECT_EQ(v, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(x, -2);
  EXPECT_EQ(ts, (std::vector<double>{1, 2}));
  EXPECT_EQ(mode, Mode::kFast);
}

TEST(Config, ErrorsNameFileLineKeyAndValue) {
  double d = 0;
  int i = 0;
  EXPECT_EQ(errorOf("a: 1\nb: big\n", [&](const ConfigFile& f) { f.root().read("b", d); }),
            "cfg.yaml:2: b = 'big': not a number");
  EXPECT_EQ(
      errorOf("b: -1\n", [&](const ConfigFile& f) { f.root().read("b", d, Bounds::positive()); }),
      "cfg.yaml:1: b = '-1': out of range, expected > 0");
  EXPECT_EQ(errorOf("s:\n  n: 2.5\n",
                    [&](const ConfigFile& f) { f.root().child("s").read("n", i, 0, 9); }),
            "cfg.yaml:2: s.n = '2.5': expected an integer in [0, 9]");
  Eigen::Vector3d v;
  EXPECT_EQ(errorOf("v: [1, 2]\n", [&](const ConfigFile& f) { f.root().read("v", v); }),
            "cfg.yaml:1: v = '[1, 2]': expected a list of 3 numbers");
  EXPECT_EQ(errorOf("v: [1, x, 3]\n", [&](const ConfigFile& f) { f.root().read("v", v); }),
            "cfg.yaml:1: v[1] = 'x': not a number");
  bool b = false;
  EXPECT_EQ(errorOf("b: yes\n", [&](const ConfigFile& f) { f.root().read("b", b); }),
            "cfg.yaml:1: b = 'yes': expected true or false");
  enum class E { kA } e = E::kA;
  EXPECT_EQ(errorOf("e: c\n",
                    [&](const ConfigFile& f) {
                      f.root().readEnum("e", e, {{"a", E::kA}});
                    }),
            "cfg.yaml:1: e = 'c': expected one of a");
}

TEST(Config, AKeyThatNothingReadIsAnErrorListingTheKnownOnes) {
  double d = 0;
  EXPECT_EQ(errorOf("a: 1\nsub:\n  x: 1\n  typo: 2\n",
                    [&](const ConfigFile& f) {
                      f.root().read("a", d);
                      f.root().child("sub").read("x", d);
                    }),
            "cfg.yaml:4: sub.typo: unknown key (known: x)");
  EXPECT_EQ(errorOf("a: 1\nother: {deep: [1, 2]}\n",
                    [&](const ConfigFile& f) {
                      f.root().read("a", d);
                      f.root().ignore("other");  // another reader's section
                    }),
            "");
}

TEST(Config, BadFilesAreOneLineErrors) {
  EXPECT_THROW(ConfigFile("/nonexistent/stride.yaml"), ConfigError);
  try {
    ConfigFile::fromString("a: [1, 2\n", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken.yaml:", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  EXPECT_THROW(ConfigFile::fromString("- a\n- b\n", "list.yaml"), ConfigError);
  EXPECT_NO_THROW(ConfigFile::fromString("", "empty.yaml").finish());
}

TEST(CommandLine, ParsesDeclaredOptionsAndRejectsOthers) {
  stride::app::CommandLine cli("tool", "[--x N]");
  cli.option("x").option("name").flag("quiet");
  const char* argv[] = {"tool", "--x", "2.5", "--name=abc", "--quiet"};
  ASSERT_TRUE(cli.parse(5, const_cast<char**>(argv)));
  EXPECT_EQ(cli.number("x", 0.0), 2.5);
  EXPECT_EQ(cli.value("name", ""), "abc");
  EXPECT_TRUE(cli.has("quiet"));
  EXPECT_EQ(cli.seconds("missing", 3.0), 3.0);

  stride::app::CommandLine bad("tool", "");
  bad.option("x");
  const char* argv2[] = {"tool", "--y", "1"};
  EXPECT_FALSE(bad.parse(3, const_cast<char**>(argv2)));
  EXPECT_EQ(bad.exitCode(), stride::app::kExitBadInput);

  stride::app::CommandLine neg("tool", "");
  neg.option("duration");
  const char* argv3[] = {"tool", "--duration", "-1"};
  ASSERT_TRUE(neg.parse(3, const_cast<char**>(argv3)));
  EXPECT_THROW((void)neg.seconds("duration", 0.0), ConfigError);
}

}  // namespace
