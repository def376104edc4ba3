// Shared by the fuzz targets (tests/fuzz): the oracle of "bad input" in the house rules.
//
// A loader given any bytes must either succeed or throw its own error type with a one-line message
// that names the file. Anything else (another exception, a crash, a hang, a leak, undefined
// behaviour under the sanitizers) is a finding: the target aborts with the input's story, so that
// libFuzzer saves the input and the replay test (fuzz_replay.*) fails on it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <string_view>

namespace stride::fuzz {

/// Aborts with a one-line reason (libFuzzer reports a deadly signal and keeps the input).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "stride fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// The bytes as a file of this process (the loaders' public entry points take paths, which
/// survive a change of the parser behind them). Rewritten for every input.
inline const std::string& writeInput(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
                                  "/stride_fuzz_" + std::to_string(::getpid()) + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("cannot write the input file " + path);
  return path;
}

/// A loader's own error: its message is one non-empty line and names the input (file name).
inline void checkErrorMessage(const std::exception& e, std::string_view source) {
  const std::string_view message = e.what();
  if (message.empty()) finding("empty error message");
  if (message.find('\n') != std::string_view::npos)
    finding("error message is not one line: " + std::string(message));
  if (!source.empty() && message.find(source) == std::string_view::npos)
    finding("error message does not name '" + std::string(source) + "': " + std::string(message));
}

}  // namespace stride::fuzz
