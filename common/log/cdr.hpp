#pragma once
// A small CDR (XCDR1, little endian) encoder/decoder for the plain structs of
// msgs/messages.hpp and log/signals.hpp, written for the recorder: the transport does not
// expose the vendors' serialisation. Layout is what a CDR decoder of the IDL expects:
//   * a 4-byte encapsulation header 00 01 00 00 (CDR_LE, no options);
//   * every primitive aligned to its own size (1, 4 or 8), counted from the first byte
//     after the encapsulation header; @final structs add no headers and no padding of
//     their own; fixed arrays are inline; boolean is one byte 0/1;
//   * bounded strings and sequences (log/bounded.hpp) as CDR strings (uint32 length with the
//     NUL, bytes, NUL) and sequences (uint32 count, elements).
// Encoding writes into a caller buffer and never allocates (it runs in the 1 kHz thread).
// Decoding checks every bound and reports the first problem with its byte offset.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "log/bounded.hpp"
#include "log/fields.hpp"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "teleop_log writes little-endian CDR by copying host values: port put()/get() first"
#endif

namespace teleop::log::cdr {

inline constexpr std::size_t kEncapsulationSize = 4;

class Writer {
 public:
  // Writes the encapsulation header; `capacity` is the buffer size in bytes.
  Writer(std::uint8_t* buffer, std::size_t capacity) noexcept : buffer_(buffer), capacity_(capacity) {
    const std::uint8_t header[kEncapsulationSize] = {0x00, 0x01, 0x00, 0x00};
    if (capacity_ < kEncapsulationSize) {
      ok_ = false;
      return;
    }
    std::memcpy(buffer_, header, kEncapsulationSize);
    size_ = kEncapsulationSize;
  }

  template <class T>
  void operator()(const char* /*name*/, const T& value) noexcept {
    if constexpr (std::is_same_v<T, bool>) {
      const std::uint8_t byte = value ? 1 : 0;
      put(&byte, 1);
    } else if constexpr (std::is_same_v<T, EmptySequence>) {
      const std::uint32_t count = 0;
      put(&count, 4);
    } else if constexpr (IsBoundedString<T>::value) {
      const std::uint32_t length = value.size + 1;
      put(&length, 4);
      for (std::uint32_t i = 0; i < value.size; ++i) put(&value.data[i], 1);
      const char nul = 0;
      put(&nul, 1);
    } else if constexpr (IsBoundedSequence<T>::value) {
      put(&value.size, 4);
      for (std::uint32_t i = 0; i < value.size; ++i) element(value.items[i]);
    } else if constexpr (std::is_enum_v<T>) {
      const auto raw = static_cast<std::underlying_type_t<T>>(value);
      put(&raw, sizeof(raw));
    } else if constexpr (std::is_arithmetic_v<T>) {
      put(&value, sizeof(T));
    } else {
      for (const auto& element : value) (*this)(nullptr, element);
    }
  }

  template <class S>
  void nested(const char* /*name*/, const S& s) noexcept {
    visit_fields(s, *this);
  }

  bool ok() const noexcept { return ok_; }
  std::size_t size() const noexcept { return size_; }

 private:
  template <class E>
  void element(const E& e) noexcept {
    if constexpr (std::is_arithmetic_v<E>) {
      (*this)(nullptr, e);
    } else {
      visit_fields(e, *this);
    }
  }
  void put(const void* data, std::size_t n) noexcept {
    const std::size_t body = size_ - kEncapsulationSize;
    const std::size_t pad = (n - body % n) % n;
    if (!ok_ || size_ + pad + n > capacity_) {
      ok_ = false;
      return;
    }
    std::memset(buffer_ + size_, 0, pad);
    std::memcpy(buffer_ + size_ + pad, data, n);
    size_ += pad + n;
  }

  std::uint8_t* buffer_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

class Reader {
 public:
  // Checks the encapsulation header; a bad one is reported by ok()/error().
  Reader(const std::uint8_t* data, std::size_t size) noexcept;

  template <class T>
  void operator()(const char* name, T& value) noexcept {
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t byte = 0;
      get(&byte, 1, name);
      if (ok_ && byte > 1) fail("boolean is neither 0 nor 1", name, offset_ - 1);
      value = byte == 1;
    } else if constexpr (std::is_same_v<T, EmptySequence>) {
      std::uint32_t count = 0;
      get(&count, 4, name);
      if (ok_ && count != 0) fail("sequence this type keeps empty has elements", name, offset_ - 4);
    } else if constexpr (IsBoundedString<T>::value) {
      std::uint32_t length = 0;
      get(&length, 4, name);
      if (ok_ && (length == 0 || length > T::kCapacity + 1)) {
        fail("string length (with NUL) is 0 or over the capacity", name, offset_ - 4);
      }
      value.size = ok_ ? length - 1 : 0;
      for (std::uint32_t i = 0; ok_ && i < value.size; ++i) get(&value.data[i], 1, name);
      char nul = 1;
      get(&nul, 1, name);
      if (ok_ && nul != 0) fail("string is not NUL-terminated", name, offset_ - 1);
    } else if constexpr (IsBoundedSequence<T>::value) {
      std::uint32_t count = 0;
      get(&count, 4, name);
      if (ok_ && count > T::kCapacity) fail("sequence longer than this type holds", name, offset_ - 4);
      value.size = ok_ ? count : 0;
      for (std::uint32_t i = 0; ok_ && i < value.size; ++i) element(value.items[i], name);
    } else if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> raw{};
      get(&raw, sizeof(raw), name);
      value = static_cast<T>(raw);
    } else if constexpr (std::is_arithmetic_v<T>) {
      get(&value, sizeof(T), name);
    } else {
      for (auto& element : value) (*this)(name, element);
    }
  }

  template <class S>
  void nested(const char* /*name*/, S& s) noexcept {
    visit_fields(s, *this);
  }

  template <class E>
  void element(E& e, const char* name) noexcept {
    if constexpr (std::is_arithmetic_v<E>) {
      (*this)(name, e);
    } else {
      visit_fields(e, *this);
    }
  }

  // After the last field: at most 7 bytes of trailing alignment padding are allowed.
  void finish() noexcept;

  bool ok() const noexcept { return ok_; }
  bool at_end() const noexcept { return offset_ >= size_; }
  // "<what> (field 'name') at payload byte N"; empty when ok().
  const std::string& error() const noexcept { return error_; }

 private:
  void get(void* out, std::size_t n, const char* name) noexcept;
  void fail(const char* what, const char* name, std::size_t at) noexcept;

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = kEncapsulationSize;
  bool ok_ = true;
  std::string error_;
};

// Encodes `sample` into `buffer`; returns the encoded size, or 0 if it does not fit.
template <class T>
std::size_t encode(const T& sample, std::uint8_t* buffer, std::size_t capacity) noexcept {
  Writer writer(buffer, capacity);
  visit_fields(sample, writer);
  return writer.ok() ? writer.size() : 0;
}

// Fills every bounded string and sequence to its capacity: the largest sample of a type.
struct Filler {
  template <class T>
  void operator()(const char* /*name*/, T& value) noexcept {
    if constexpr (IsBoundedString<T>::value) {
      value.size = T::kCapacity;
    } else if constexpr (IsBoundedSequence<T>::value) {
      value.size = T::kCapacity;
      for (auto& e : value.items) {
        if constexpr (!std::is_arithmetic_v<std::decay_t<decltype(e)>>) visit_fields(e, *this);
      }
    }
  }
  template <class S>
  void nested(const char* /*name*/, S& s) noexcept {
    visit_fields(s, *this);
  }
};

// The largest encoded size of T: its fixed size, or with every bounded string and sequence
// full. A ring slot must hold this much.
template <class T>
std::size_t encoded_size() noexcept {
  T largest{};
  Filler filler;
  visit_fields(largest, filler);
  std::array<std::uint8_t, 4096> scratch{};
  return encode(largest, scratch.data(), scratch.size());
}

// kAccept (recorded files only): a payload that ends right before AppendedFields<T>::kFirst
// is a record of T's older layout and decodes, the newer fields at their defaults. kRefuse
// (what a DDS peer's decoder does): every field must be there.
enum class OlderLayouts { kRefuse, kAccept };

// Walks the top-level fields of T for a Reader, and stops at AppendedFields<T>::kFirst if the
// payload ends right there and older layouts are accepted.
template <class T>
class LayoutReader {
 public:
  LayoutReader(Reader& reader, OlderLayouts older) noexcept
      : reader_(reader), accept_(older == OlderLayouts::kAccept) {}
  template <class F>
  void operator()(const char* name, F& field) noexcept {
    if (!older(name)) reader_(name, field);
  }
  template <class S>
  void nested(const char* name, S& s) noexcept {
    if (!older(name)) reader_.nested(name, s);
  }

 private:
  bool older(const char* name) noexcept {
    const char* first = AppendedFields<T>::kFirst;
    if (accept_ && !older_ && first != nullptr && reader_.ok() && reader_.at_end() && std::strcmp(name, first) == 0)
      older_ = true;
    return older_;
  }
  Reader& reader_;
  bool accept_;
  bool older_ = false;
};

// Decodes `data` into `out`; returns false and sets `error` on any problem.
template <class T>
bool decode(const std::uint8_t* data, std::size_t size, T& out, std::string& error,
            OlderLayouts older = OlderLayouts::kRefuse) {
  Reader reader(data, size);
  LayoutReader<T> layout(reader, older);
  if (reader.ok()) visit_fields(out, layout);
  if (reader.ok()) reader.finish();
  if (!reader.ok()) error = reader.error();
  return reader.ok();
}

}  // namespace teleop::log::cdr
