#pragma once
// One field list per struct, written once as an X-macro, from which the struct itself, its
// equality and its visitor are generated (Drake's one Serialize() per struct, in C++17):
//
//   #define MY_FIELDS(X)  X(std::uint32_t, id, 0)  X(Double3, p_W, {}) /* [m] in W */
//   TELEOP_FIELD_STRUCT(My, MY_FIELDS);
//
// Each entry is X(type, name, default); a type with a comma needs an alias (Double3), a
// default with a comma a named constant (kIdentityWxyz). Everything else that walks fields
// is built on the list too: the vendor converters (common/transport/<vendor>/*_fields.hpp),
// the CDR coder and the CSV export (common/log), the lockstep trace. Adding a field is one
// line in the list (plus the IDL, for a message).
//
// visit_fields(s, v) calls, in list order, v.nested(name, field) for a field that has a field
// list itself and v(name, field) for any other; S may be const (encoding) or not (decoding).

#include <array>
#include <type_traits>

namespace teleop::msgs {

using Double3 = std::array<double, 3>;
using Double4 = std::array<double, 4>;
using Double6 = std::array<double, 6>;
inline constexpr Double4 kIdentityWxyz{1, 0, 0, 0};  // identity quaternion [w,x,y,z]

// True for a struct declared with TELEOP_FIELD_STRUCT.
template <class T, class = void>
struct HasFieldList : std::false_type {};
template <class T>
struct HasFieldList<T, std::void_t<typename T::FieldListTag>> : std::true_type {};
template <class T>
inline constexpr bool kHasFieldList = HasFieldList<std::remove_const_t<T>>::value;

template <class V, class F>
void visit_field(V& v, const char* name, F& field) {
  if constexpr (kHasFieldList<F>) {
    v.nested(name, field);
  } else {
    v(name, field);
  }
}

template <class S, class V, std::enable_if_t<kHasFieldList<S>, int> = 0>
void visit_fields(S& s, V& v) {
  std::remove_const_t<S>::visit_members(s, v);
}

}  // namespace teleop::msgs

#define TELEOP_FIELD_MEMBER(type, name, init) type name = init;
#define TELEOP_FIELD_VISIT(type, name, init) ::teleop::msgs::visit_field(v, #name, s.name);
#define TELEOP_FIELD_EQUAL(type, name, init) &&a.name == b.name

// Declares struct Name with the fields of LIST, field-by-field ==/!= and visit_members (used
// through teleop::msgs::visit_fields). Hidden friends, so they are found in any namespace.
#define TELEOP_FIELD_STRUCT(Name, LIST)                                                      \
  struct Name {                                                                              \
    LIST(TELEOP_FIELD_MEMBER)                                                                \
    using FieldListTag = void;                                                               \
    template <class S, class V>                                                              \
    static void visit_members(S& s, V& v) {                                                  \
      LIST(TELEOP_FIELD_VISIT)                                                               \
    }                                                                                        \
    friend bool operator==(const Name& a, const Name& b) { return true LIST(TELEOP_FIELD_EQUAL); } \
    friend bool operator!=(const Name& a, const Name& b) { return !(a == b); }              \
  }
