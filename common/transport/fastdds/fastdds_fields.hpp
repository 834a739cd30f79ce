#pragma once
// Conversion between a plain struct (msgs/field_list.hpp) and its fastddsgen-generated class
// (a member `m` is read by `m()` const and written through the `m()` reference), built from
// the plain struct's field list: one line per message, no field written here. Includes no
// Fast DDS header (the generated types are template arguments), so a test can check it on a
// stand-in type; allocation-free.

#include <type_traits>

#include "msgs/field_list.hpp"

namespace teleop::transport::fastdds {

// Specialised by TELEOP_FASTDDS_CONVERTER for each plain struct.
template <class Plain>
struct Converter;

// One field. A nested struct goes through its own Converter; the wire carries the mode as a
// plain octet and out-of-range values are passed through, so the application's validation
// sees (and rejects) them instead of the transport hiding them. Arrays are std::array on
// both sides.
template <class Plain, class Generated>
void field_to_dds(const Plain& in, Generated& out) {
  if constexpr (msgs::kHasFieldList<Plain>) {
    Converter<Plain>::to_dds(in, out);
  } else if constexpr (std::is_enum_v<Plain>) {
    out = static_cast<Generated>(in);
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
  } else {
    static_assert(std::is_same_v<Plain, Generated>, "IDL and plain field types differ");
    out = in;
  }
}

}  // namespace teleop::transport::fastdds

#define TELEOP_FASTDDS_FIELD_TO(type, name, init) field_to_dds(in.name, out.name());
#define TELEOP_FASTDDS_FIELD_FROM(type, name, init) field_from_dds(in.name(), out.name);

// Converter<Plain> for the generated class Gen, from Plain's field list LIST. Use inside
// namespace teleop::transport::fastdds.
#define TELEOP_FASTDDS_CONVERTER(Plain, Gen, LIST)                                      \
  template <>                                                                           \
  struct Converter<Plain> {                                                             \
    using Generated = Gen;                                                              \
    static void to_dds(const Plain& in, Gen& out) { LIST(TELEOP_FASTDDS_FIELD_TO) }     \
    static void from_dds(const Gen& in, Plain& out) { LIST(TELEOP_FASTDDS_FIELD_FROM) } \
  }
