// Fast DDS receive path of every topic type: the type stride::bus registers (the fastddsgen
// PubSubType wrapped in SafePubSubType) deserializes raw bytes, then the generated conversion and
// the finite check (what stride::bus does per sample). Without the wrapper this found, in its
// first second, a sample that throws out of the generated deserialize (a bool byte of 2).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <memory>

#include "cdr_types.hpp"
#include "fuzz_support.hpp"
#include "fastdds_safe_type.hpp"
#include "stride/msg/fastdds_convert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  stride::fuzz::withTopicType(data[0], [&]<class T>() {
    using Vendor = stride::msg::fastdds::VendorType<T>;
    static stride::bus::detail::SafePubSubType<typename Vendor::PubSubType> type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
    if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
    payload.length = static_cast<std::uint32_t>(size - 1);
    auto sample = std::make_unique<typename Vendor::Type>();
    if (!type.deserialize(&payload, sample.get())) return;
    auto plain = std::make_unique<T>();
    stride::msg::fastdds::fromVendor(*sample, *plain);
    stride::fuzz::checkPlain(*plain);
  });
  return 0;
}
