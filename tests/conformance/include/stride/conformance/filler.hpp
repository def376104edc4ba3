// Deterministic "every field distinct and non-default" values for the conformance suite.
//
// The generated fill(T&, Filler&) functions (gen_fill.py, from the IDL) visit every leaf of a
// message and ask the filler for its next value. Leaf k of a message filled with seed s gets a
// value derived from (s, k) that is distinct from every other leaf, far from the type's default,
// and uses the high bits and the sign of its type, so that a truncated, byte-swapped or shifted
// field on the wire shows up as a mismatch.
#pragma once

#include <cstdint>
#include <type_traits>

#include "stride/msg/messages.hpp"

namespace stride::conformance {

class Filler {
 public:
  // seed 0 sets every boolean true; other seeds alternate them, so a swapped pair is caught too.
  explicit Filler(std::uint32_t seed) : seed_(seed), k_(std::uint64_t{seed} * 100'000u) {}

  template <class T>
  void put(T& x) {
    const std::uint64_t k = ++k_;
    if constexpr (std::is_same_v<T, bool>) {
      x = seed_ == 0 ? true : (k % 2 == 0);
    } else if constexpr (std::is_floating_point_v<T>) {
      // exact in binary, sign alternates, magnitude grows with k: 1.125, -2.25, 3.375, ...
      const double magnitude = static_cast<double>(k % 1'000'000) * 1.125 + 0.0078125;
      x = static_cast<T>(k % 2 == 0 ? -magnitude : magnitude);
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      using U = std::make_unsigned_t<T>;
      // negative, with bits set near the top of the type
      const U high = static_cast<U>(U{0x5A} << (8 * sizeof(T) - 8));
      x = static_cast<T>(-static_cast<T>(static_cast<U>(high | static_cast<U>(k)) >> 1));
    } else if constexpr (std::is_integral_v<T>) {
      const T high = static_cast<T>(T{0xA5} << (8 * sizeof(T) - 8));
      x = static_cast<T>(high | static_cast<T>(k));
    } else {
      static_assert(sizeof(T) == 0, "Filler::put: unsupported type");
    }
  }

  // A non-default enumerator of an enum with `count` enumerators (never the first one).
  std::uint32_t nextEnum(std::uint32_t count) {
    const std::uint64_t k = ++k_;
    return count <= 1 ? 0u : static_cast<std::uint32_t>(1 + k % (count - 1));
  }

  // Fills a bounded string with printable characters that depend on k: to its full capacity with
  // seed 0, to half of it with other seeds. Patterns alternate on the wire, so a shorter string
  // follows a longer one in the writer's reused vendor sample (Fast DDS 2.9 once sent the longer
  // one's tail there).
  template <std::size_t N>
  void putString(msg::BoundedString<N>& s) {
    const std::uint64_t k = ++k_;
    const std::size_t length = seed_ == 0 ? N : N / 2;
    char text[N];
    for (std::size_t i = 0; i < length; ++i) {
      text[i] = static_cast<char>('!' + (k * 7 + i * 13) % 94);
    }
    s.assign(std::string_view(text, length));
  }

 private:
  std::uint32_t seed_;
  std::uint64_t k_;
};

template <class T>
requires std::is_arithmetic_v<T>
inline void fillValue(T& x, Filler& f) { f.put(x); }

template <std::size_t N>
inline void fillValue(msg::BoundedString<N>& s, Filler& f) {
  f.putString(s);
}

}  // namespace stride::conformance
