// Scenario loader (plant): stride::plant::loadScenario(path) on any bytes.
#include "fuzz_support.hpp"
#include "stride/plant/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = stride::fuzz::writeInput(data, size, ".yaml");
  try {
    const auto scenario = stride::plant::loadScenario(path);
    (void)scenario;
  } catch (const stride::plant::ScenarioError& e) {
    stride::fuzz::checkErrorMessage(e, path);
  }
  return 0;
}
