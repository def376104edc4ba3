// A fastddsgen PubSubType whose deserialize never throws (issue #16, found by fuzz_cdr_fastdds).
//
// fastddsgen 2.3's generated deserialize catches only NotEnoughMemoryException; any other Fast CDR
// exception (a bool byte other than 0 or 1, an unknown encapsulation) leaves it, and from there the
// middleware thread that takes the sample: one malformed sample from any participant on the domain
// terminated the reading process. Here every exception is a rejected sample (false), which Fast
// DDS drops; the count is kept for the reader's status (rejected_invalid).
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <cstdint>
#include <exception>

namespace stride::bus::detail {

template <class Generated>
class SafePubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (Generated::deserialize(payload, data)) return true;
    } catch (const eprosima::fastcdr::exception::Exception&) {
    } catch (const std::exception&) {
    }
    rejected_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Samples this type failed to decode, since it was registered (all readers of the participant).
  [[nodiscard]] std::uint64_t rejected() const { return rejected_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace stride::bus::detail
