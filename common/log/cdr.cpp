#include "log/cdr.hpp"

#include <cstdio>

namespace teleop::log::cdr {

Reader::Reader(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {
  if (size_ < kEncapsulationSize) {
    fail("payload shorter than the 4-byte encapsulation header", nullptr, 0);
    return;
  }
  // Only plain little-endian CDR (XCDR1) is written by us and understood here.
  if (data_[0] != 0x00 || data_[1] != 0x01) {
    char what[96];
    std::snprintf(what, sizeof(what), "unsupported encapsulation 0x%02x%02x (expected 0x0001 CDR_LE)",
                  data_[0], data_[1]);
    fail(what, nullptr, 0);
  }
}

void Reader::get(void* out, std::size_t n, const char* name) noexcept {
  if (!ok_) return;
  const std::size_t body = offset_ - kEncapsulationSize;
  const std::size_t pad = (n - body % n) % n;
  if (offset_ + pad + n > size_) {
    fail("payload ends inside a field", name, offset_);
    return;
  }
  std::memcpy(out, data_ + offset_ + pad, n);
  offset_ += pad + n;
}

void Reader::finish() noexcept {
  if (ok_ && size_ - offset_ > 7) fail("unexpected bytes after the last field", nullptr, offset_);
}

void Reader::fail(const char* what, const char* name, std::size_t at) noexcept {
  if (!ok_) return;
  ok_ = false;
  try {
    error_ = what;
    if (name) error_ += std::string(" (field '") + name + "')";
    error_ += " at payload byte " + std::to_string(at);
  } catch (...) {
    // Out of memory while describing the error: the flag alone still reports it.
  }
}

}  // namespace teleop::log::cdr
