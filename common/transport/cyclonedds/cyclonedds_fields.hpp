#pragma once
// Conversion between a plain struct (msgs/field_list.hpp) and its idlc-generated C struct,
// built from the plain struct's field list: one line per message, no field written here.
// Includes no Cyclone header (the generated types are template arguments), so a test can
// check it on a stand-in type; allocation-free.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "msgs/field_list.hpp"

namespace teleop::transport::cyclonedds {

// Specialised by TELEOP_CYCLONEDDS_CONVERTER for each plain struct.
template <class Plain>
struct Converter;

// One field. A nested struct goes through its own Converter; an enum (the mode byte) is
// copied as is, so an unknown value stays unknown: validating it is the receiver's job, which
// counts and logs rejects. A std::array becomes the C array of the same length.
template <class Plain, class Generated>
void field_to_dds(const Plain& in, Generated& out) {
  if constexpr (msgs::kHasFieldList<Plain>) {
    Converter<Plain>::to_dds(in, out);
  } else if constexpr (std::is_enum_v<Plain>) {
    out = static_cast<Generated>(in);
  } else if constexpr (std::is_array_v<Generated>) {
    static_assert(std::tuple_size<Plain>::value == std::extent_v<Generated>, "IDL and plain array lengths differ");
    std::copy(in.begin(), in.end(), out);
  } else {
    static_assert(std::is_same_v<Plain, Generated>, "IDL and plain field types differ");
    out = in;
  }
}

template <class Generated, class Plain>
void field_from_dds(const Generated& in, Plain& out) {
  if constexpr (msgs::kHasFieldList<Plain>) {
    Converter<Plain>::from_dds(in, out);
  } else if constexpr (std::is_enum_v<Plain>) {
    out = static_cast<Plain>(in);
  } else if constexpr (std::is_array_v<Generated>) {
    static_assert(std::tuple_size<Plain>::value == std::extent_v<Generated>, "IDL and plain array lengths differ");
    std::copy(in, in + std::extent_v<Generated>, out.begin());
  } else {
    static_assert(std::is_same_v<Plain, Generated>, "IDL and plain field types differ");
    out = in;
  }
}

template <class Plain>
void to_dds(const Plain& in, typename Converter<Plain>::Generated& out) {
  Converter<Plain>::to_dds(in, out);
}
template <class Plain>
void from_dds(const typename Converter<Plain>::Generated& in, Plain& out) {
  Converter<Plain>::from_dds(in, out);
}

}  // namespace teleop::transport::cyclonedds

#define TELEOP_CYCLONEDDS_FIELD_TO(type, name, init) field_to_dds(in.name, out.name);
#define TELEOP_CYCLONEDDS_FIELD_FROM(type, name, init) field_from_dds(in.name, out.name);

// Converter<Plain> for the generated C struct Gen, from Plain's field list LIST. Use inside
// namespace teleop::transport::cyclonedds. The C struct lays out the same members as the
// plain one (std::array is a C array, the mode enum a byte), so equal sizes is the check
// that the IDL and the list hold the same fields: one missing from the list fails the build,
// unless it fits in alignment padding.
#define TELEOP_CYCLONEDDS_CONVERTER(Plain, Gen, LIST)                                      \
  template <>                                                                              \
  struct Converter<Plain> {                                                                \
    static_assert(sizeof(Plain) == sizeof(Gen), "the IDL and the field list of " #Plain " differ"); \
    using Generated = Gen;                                                                 \
    static void to_dds(const Plain& in, Gen& out) { LIST(TELEOP_CYCLONEDDS_FIELD_TO) }     \
    static void from_dds(const Gen& in, Plain& out) { LIST(TELEOP_CYCLONEDDS_FIELD_FROM) } \
  }
