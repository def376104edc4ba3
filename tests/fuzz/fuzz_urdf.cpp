// URDF loader (common/model): stride::model::loadRobotModel(path) on any bytes.
#include "fuzz_support.hpp"
#include "stride/model/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = stride::fuzz::writeInput(data, size, ".urdf");
  try {
    const auto model = stride::model::loadRobotModel(path);
    (void)model;
  } catch (const stride::model::ModelError& e) {
    stride::fuzz::checkErrorMessage(e, path);
  }
  return 0;
}
