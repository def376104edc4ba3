// The identity table (stride/bus/security_policy.hpp) against the topic table and the services'
// own declarations, and the bus's identity checks that need no DDS traffic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>

#include "stride/bus/bus.hpp"
#include "stride/bus/security_policy.hpp"
#include "stride/mpc/contract.hpp"

namespace {

namespace bus = stride::bus;
namespace sec = stride::bus::security;

std::set<std::string_view> asSet(std::span<const std::string_view> names) {
  return {names.begin(), names.end()};
}

TEST(SecurityPolicy, EveryStackTopicIsInTheTopicTableOnceAndEveryEncryptedStreamToo) {
  for (const auto& id : sec::kStackPolicy.identities) {
    for (const auto list : {id.publishes, id.subscribes}) {
      EXPECT_EQ(asSet(list).size(), list.size()) << id.name << " names a topic twice";
      for (const auto& topic : list) {
        EXPECT_NE(bus::topics::find(topic), nullptr) << id.name << ": '" << topic << "'";
      }
    }
  }
  const std::set<std::string_view> encrypted = asSet(sec::kStackPolicy.encrypted_topics);
  EXPECT_EQ(encrypted, (std::set<std::string_view>{bus::topics::kRobotState.spec.name,
                                                   bus::topics::kJointCommand.spec.name,
                                                   bus::topics::kLocomotionPlan.spec.name}));
}

TEST(SecurityPolicy, IdentityNamesAreUniqueAndFindable) {
  std::set<std::string_view> names;
  for (const auto* policy : sec::kPolicies) {
    for (const auto& id : policy->identities) {
      EXPECT_TRUE(names.insert(id.name).second) << "identity '" << id.name << "' twice";
      EXPECT_EQ(sec::findIdentity(*policy, id.name), &id);
    }
  }
  EXPECT_EQ(sec::findIdentity(sec::kStackPolicy, "nobody"), nullptr);
}

// Only the wbc commands the joints and only the planners (the MPC and the two baselines) plan: the
// two topics that move the robot.
TEST(SecurityPolicy, OnlyTheWbcPublishesJointCommandAndOnlyTheMpcLocomotionPlan) {
  for (const auto& id : sec::kStackPolicy.identities) {
    const auto out = asSet(id.publishes);
    EXPECT_EQ(out.count(bus::topics::kJointCommand.spec.name) == 1, id.name == "wbc") << id.name;
    const bool planner = id.name == "mpc" || id.name == "wmg" || id.name == "hlip";
    EXPECT_EQ(out.count(bus::topics::kLocomotionPlan.spec.name) == 1, planner) << id.name;
  }
  EXPECT_TRUE(sec::findIdentity(sec::kStackPolicy, "monitor")->publishes.empty());
}

// stride-mpc declares its endpoints in code (mpcServiceContract); the grant must be exactly that,
// or the secure MPC could not open an endpoint it needs, or could open one it does not.
TEST(SecurityPolicy, TheMpcGrantIsTheMpcServiceContract) {
  const auto contract = stride::mpc::mpcServiceContract();
  const sec::Identity* mpc = sec::findIdentity(sec::kStackPolicy, "mpc");
  ASSERT_NE(mpc, nullptr);
  EXPECT_EQ(asSet(mpc->publishes), asSet(contract.publishes));
  EXPECT_EQ(asSet(mpc->subscribes), asSet(contract.subscribes));
}

TEST(SecurityFiles, LayoutOfTheSetupFolder) {
  const bus::SecurityFiles f = bus::securityFilesIn("/s", "plant");
  EXPECT_EQ(f.identity_ca, "/s/identity_ca.pem");
  EXPECT_EQ(f.permissions_ca, "/s/permissions_ca.pem");
  EXPECT_EQ(f.governance, "/s/governance.p7s");
  EXPECT_EQ(f.identity_certificate, "/s/plant/cert.pem");
  EXPECT_EQ(f.private_key, "/s/plant/key.pem");
  EXPECT_EQ(f.permissions, "/s/plant/permissions.p7s");
  EXPECT_EQ(f.identity, "plant");
}

TEST(SecurityFiles, FromTheEnvironment) {
  unsetenv("STRIDE_SECURITY_DIR");
  EXPECT_FALSE(bus::securityFromEnvironment().has_value());
  setenv("STRIDE_SECURITY_DIR", "/s", 1);
  setenv("STRIDE_SERVICE", "wbc", 1);
  unsetenv("STRIDE_SECURITY_IDENTITY");
  ASSERT_TRUE(bus::securityFromEnvironment().has_value());
  EXPECT_EQ(bus::securityFromEnvironment()->permissions, "/s/wbc/permissions.p7s");
  setenv("STRIDE_SECURITY_IDENTITY", "monitor", 1);
  EXPECT_EQ(bus::securityFromEnvironment()->identity, "monitor");
  unsetenv("STRIDE_SECURITY_IDENTITY");
  unsetenv("STRIDE_SERVICE");
  try {
    (void)bus::securityFromEnvironment();
    ADD_FAILURE() << "no identity named, no error";
  } catch (const bus::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("no identity is named"), std::string::npos) << e.what();
  }
  unsetenv("STRIDE_SECURITY_DIR");
}

TEST(SecurityFiles, MissingFileIsNamedAndInprocRefusesAnIdentity) {
  const bus::SecurityFiles f = bus::securityFilesIn("/nonexistent", "plant");
  try {
    bus::checkSecurityFiles(f);
    ADD_FAILURE() << "missing files accepted";
  } catch (const bus::BusError& e) {
    EXPECT_STREQ(
        e.what(),
        "stride::bus: security: cannot read the identity CA '/nonexistent/identity_ca.pem' "
        "of identity 'plant' (No such file or directory)");
  }
  EXPECT_THROW((void)bus::makeParticipant({.vendor = bus::Vendor::kInproc, .security = f}),
               bus::BusError);
  // a secure domain goes up to 230 (Cyclone's access control); checked before the files
  try {
    (void)bus::makeParticipant({.vendor = bus::Vendor::kFast, .domain_id = 231, .security = f});
    ADD_FAILURE() << "domain 231 accepted";
  } catch (const bus::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("domain id 231 is above 230"), std::string::npos)
        << e.what();
  }
}

}  // namespace
