#pragma once
// Fixed-capacity stand-ins for IDL `string` and `sequence<T>`, so a recordable type with
// variable-length fields (the Foxglove schemas) still lives in a preallocated ring slot and
// is encoded without allocation. CDR (log/cdr.hpp) writes the used part only: a string as
// uint32 length (including the NUL) + bytes + NUL, a sequence as uint32 count + elements.
// EmptySequence is a sequence this project never fills (e.g. SceneEntity.models): it
// encodes as count 0 and decodes only a count of 0.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace teleop::log {

template <std::size_t N>
struct BoundedString {
  static constexpr std::size_t kCapacity = N;
  std::array<char, N> data{};
  std::uint32_t size = 0;

  BoundedString() = default;
  // Truncates to N characters (frame names and ids are short constants).
  BoundedString(std::string_view s) noexcept { assign(s); }  // NOLINT: implicit on purpose
  void assign(std::string_view s) noexcept {
    size = static_cast<std::uint32_t>(std::min(s.size(), N));
    std::copy_n(s.data(), size, data.data());
  }
  std::string_view view() const noexcept { return {data.data(), size}; }
};

template <class T, std::size_t N>
struct BoundedSequence {
  static constexpr std::size_t kCapacity = N;
  std::array<T, N> items{};
  std::uint32_t size = 0;

  // Returns the new element, or nullptr when full.
  T* push() noexcept { return size < N ? &items[size++] : nullptr; }
};

struct EmptySequence {};

template <class T>
struct IsBoundedString : std::false_type {};
template <std::size_t N>
struct IsBoundedString<BoundedString<N>> : std::true_type {};
template <class T>
struct IsBoundedSequence : std::false_type {};
template <class T, std::size_t N>
struct IsBoundedSequence<BoundedSequence<T, N>> : std::true_type {};

}  // namespace teleop::log
