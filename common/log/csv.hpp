#pragma once
// CSV columns and values of any type with a field list (log/fields.hpp, msgs/field_list.hpp),
// one line per sample: what `teleop-log export --csv` and the lockstep trace write. Nested
// structs are columns "header.stamp_ns"; array elements "p_WSref[0]" (kBracket) or
// "p_MH_0" (kUnderscore); every column, including the first, is preceded by a comma.
// Values: booleans and enums as integers, integers exactly, doubles with 17 significant
// digits (round-trip exact).

#include <cstdio>
#include <string>
#include <type_traits>

#include "log/fields.hpp"

namespace teleop::log {

enum class ArrayColumns { kBracket, kUnderscore };

struct CsvColumns {
  ArrayColumns arrays = ArrayColumns::kBracket;
  std::string prefix;
  std::string line;

  template <class T>
  void operator()(const char* name, const T& value) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      line += "," + prefix + name;
    } else {
      for (std::size_t i = 0; i < value.size(); ++i) {
        const std::string index = std::to_string(i);
        line += "," + prefix + name + (arrays == ArrayColumns::kBracket ? "[" + index + "]" : "_" + index);
      }
    }
  }
  template <class S>
  void nested(const char* name, const S& s) {
    const std::string saved = prefix;
    prefix += std::string(name) + ".";
    visit_fields(s, *this);
    prefix = saved;
  }
};

struct CsvValues {
  std::string line;

  template <class T>
  void operator()(const char* /*name*/, const T& value) {
    if constexpr (std::is_same_v<T, bool>) {
      line += value ? ",1" : ",0";
    } else if constexpr (std::is_enum_v<T>) {
      append(",%u", static_cast<unsigned>(value));
    } else if constexpr (std::is_floating_point_v<T>) {
      append(",%.17g", static_cast<double>(value));
    } else if constexpr (std::is_signed_v<T>) {
      append(",%lld", static_cast<long long>(value));
    } else if constexpr (std::is_arithmetic_v<T>) {
      append(",%llu", static_cast<unsigned long long>(value));
    } else {
      for (const auto& element : value) (*this)(nullptr, element);
    }
  }
  template <class S>
  void nested(const char* /*name*/, const S& s) {
    visit_fields(s, *this);
  }

 private:
  template <class V>
  void append(const char* format, V value) {
    char buffer[32];
    const int n = std::snprintf(buffer, sizeof buffer, format, value);
    line.append(buffer, static_cast<std::size_t>(n));
  }
};

// The header line (without the leading comma) and one row of T.
template <class T>
std::string csv_columns(ArrayColumns arrays = ArrayColumns::kBracket) {
  CsvColumns c{arrays, {}, {}};
  T prototype{};
  visit_fields(prototype, c);
  return c.line.substr(1);
}
template <class T>
std::string csv_values(const T& sample) {
  CsvValues v;
  visit_fields(sample, v);
  return v.line.substr(1);
}

}  // namespace teleop::log
