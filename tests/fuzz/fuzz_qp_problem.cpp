// QP problem-file loader (common/qp): readProblemFile(path), then validate() of what it read.
#include "fuzz_support.hpp"
#include "stride/qp/problem_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = stride::fuzz::writeInput(data, size, ".json");
  try {
    const auto file = stride::qp::readProblemFile(path);
    const auto report = stride::qp::validate(file.problem);
    (void)report;
  } catch (const stride::qp::ProblemFileError& e) {
    stride::fuzz::checkErrorMessage(e, path);
  }
  return 0;
}
