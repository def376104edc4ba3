// The topic types, indexed, for the CDR fuzz targets: the first input byte picks the type
// (modulo their number), the rest is the serialized payload as it arrives from the wire
// (4-byte encapsulation header, then XCDR1).
#pragma once

#include <cstddef>
#include <cstdint>

#include "stride/msg/messages.hpp"

namespace stride::fuzz {

// Calls f.template operator()<T>() for the type with index k % count.
template <class F>
void withTopicType(std::uint8_t k, F&& f) {
  std::uint8_t index = 0;
  constexpr std::uint8_t count = 0
#define STRIDE_FUZZ_COUNT(T) +1
      STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_FUZZ_COUNT)
#undef STRIDE_FUZZ_COUNT
      ;
  const std::uint8_t wanted = static_cast<std::uint8_t>(k % count);
#define STRIDE_FUZZ_PICK(T)                                     \
  if (index++ == wanted) {                                      \
    f.template operator()<::stride::msg::T>();                  \
    return;                                                     \
  }
  STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_FUZZ_PICK)
#undef STRIDE_FUZZ_PICK
}

/// What a reader does with a decoded sample: the finite check and, when it fails, the field path.
template <class T>
void checkPlain(const T& plain) {
  if (!msg::isFinite(plain)) {
    const std::string field = msg::nonFiniteField(plain);
    if (field.empty()) {
      std::fprintf(stderr, "stride fuzz finding: non-finite sample without a field path\n");
      std::abort();
    }
  }
  std::string json;
  msg::appendJson(json, plain);
}

}  // namespace stride::fuzz
