// Writes the seed corpus of the CDR fuzz targets: for every topic type, its index byte and the
// Fast DDS serialization (encapsulation + XCDR1) of a default sample and of two fill patterns.
//   fuzz_cdr_seeds DIR
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "cdr_types.hpp"
#include "stride/msg/fastdds_convert.hpp"
#include "stride/msg/test_pattern.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  for (int k = 0; k < 11; ++k) {
    stride::fuzz::withTopicType(static_cast<std::uint8_t>(k), [&]<class T>() {
      using Vendor = stride::msg::fastdds::VendorType<T>;
      typename Vendor::PubSubType type;
      for (int seed = -1; seed < 2; ++seed) {
        auto plain = std::make_unique<T>(seed < 0 ? T{} : stride::msg::makePattern<T>(seed));
        auto vendor = std::make_unique<typename Vendor::Type>();
        stride::msg::fastdds::toVendor(*plain, *vendor);
        eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
        if (!type.serialize(vendor.get(), &payload)) std::abort();
        std::ofstream out(dir + "/" + std::string(stride::msg::TypeInfo<T>::kName).substr(8) +
                              "_" + std::to_string(seed + 1) + ".bin",
                          std::ios::binary);
        const char index = static_cast<char>(k);
        out.write(&index, 1);
        out.write(reinterpret_cast<const char*>(payload.data), payload.length);
      }
    });
  }
  return 0;
}
