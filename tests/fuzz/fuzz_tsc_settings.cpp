// Whole-body controller configuration loader: stride::wbc::loadTscSettings(path) on any bytes.
#include "fuzz_support.hpp"
#include "stride/wbc/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = stride::fuzz::writeInput(data, size, ".yaml");
  try {
    const auto settings = stride::wbc::loadTscSettings(path);
    (void)settings;
  } catch (const stride::wbc::SettingsError& e) {
    stride::fuzz::checkErrorMessage(e, path);
  }
  return 0;
}
