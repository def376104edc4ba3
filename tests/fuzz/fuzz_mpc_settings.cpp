// MPC configuration loader: stride::mpc::loadMpcSettings(path) on any bytes.
#include "fuzz_support.hpp"
#include "stride/mpc/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = stride::fuzz::writeInput(data, size, ".yaml");
  try {
    const auto settings = stride::mpc::loadMpcSettings(path);
    (void)settings;
  } catch (const stride::mpc::MpcConfigError& e) {
    stride::fuzz::checkErrorMessage(e, path);
  }
  return 0;
}
