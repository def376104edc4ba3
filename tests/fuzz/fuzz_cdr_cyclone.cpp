// Cyclone DDS receive path of every topic type, as ddsi's default serdata does it: the
// encapsulation header, dds_stream_normalize (validates the CDR against the type's ops), then
// dds_stream_read_sample into the idlc struct, the generated conversion and the finite check.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>

#include <cstring>
#include <memory>
#include <vector>

#include "cdr_types.hpp"
#include "fuzz_support.hpp"
#include "stride/msg/cyclone_convert.hpp"

namespace {

// The parts of a default sertype that normalize and read use, from the idlc descriptor.
ddsi_sertype_default makeSertype(const dds_topic_descriptor_t* desc) {
  ddsi_sertype_default st;
  std::memset(&st, 0, sizeof st);
  st.encoding_format = CDR_ENC_FORMAT_PLAIN;
  st.write_encoding_version = CDR_ENC_VERSION_1;
  st.type.size = desc->m_size;
  st.type.align = desc->m_align;
  st.type.flagset = desc->m_flagset;
  st.type.ops.nops = dds_stream_countops(desc->m_ops, desc->m_nkeys, desc->m_keys);
  st.type.ops.ops = const_cast<uint32_t*>(desc->m_ops);
  return st;  // opt_size 0: no memcpy shortcut, every field goes through the ops
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 + 4) return 0;
  stride::fuzz::withTopicType(data[0], [&]<class T>() {
    using Vendor = stride::msg::cyclone::VendorType<T>;
    static const ddsi_sertype_default st = makeSertype(Vendor::descriptor());
    // encapsulation: CDR_BE 0x0000 or CDR_LE 0x0001 (XCDR1, what stride sends); others dropped
    const std::uint8_t* header = data + 1;
    if (header[0] != 0 || header[1] > 1) return;
    const bool little_endian = header[1] == 1;
    const bool bswap = little_endian != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
    std::vector<unsigned char> body(data + 5, data + size);  // normalize swaps in place
    std::uint32_t actual = 0;
    if (body.empty()) return;
    if (!dds_stream_normalize(body.data(), static_cast<std::uint32_t>(body.size()), bswap,
                              CDR_ENC_VERSION_1, &st, false, &actual)) {
      return;  // rejected, as the receive path drops it
    }
    auto sample = std::make_unique<typename Vendor::Type>();
    std::memset(sample.get(), 0, sizeof(typename Vendor::Type));
    dds_istream_t is;
    dds_istream_init(&is, actual, body.data(), CDR_ENC_VERSION_1);
    dds_stream_read_sample(&is, sample.get(), &st);
    dds_istream_fini(&is);
    auto plain = std::make_unique<T>();
    stride::msg::cyclone::fromVendor(*sample, *plain);
    stride::fuzz::checkPlain(*plain);
  });
  return 0;
}
