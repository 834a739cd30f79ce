#pragma once
// Chunk compression of MCAP files: the spec's "zstd" (a zstd frame) and "lz4" (an LZ4 frame,
// not a raw block), or none (""). The compressor keeps its context between chunks so the
// writer thread allocates nothing per chunk but the output's growth.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::log::mcap {

enum class Compression : std::uint8_t { kNone, kZstd, kLz4 };

// The spec's name: "", "zstd", "lz4".
std::string_view compression_name(Compression c) noexcept;
// Accepts the spec's names and "none" (a config value cannot be an empty string in every
// format); returns false for anything else.
bool parse_compression(std::string_view name, Compression& out) noexcept;

class Compressor {
 public:
  explicit Compressor(Compression compression);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  Compression compression() const noexcept { return compression_; }
  // Appends the compressed form of [data, data + size) to `out`. Throws std::runtime_error
  // naming the codec if it fails (only on a library bug or memory exhaustion).
  void compress(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out);

 private:
  Compression compression_;
  void* context_ = nullptr;  // ZSTD_CCtx* or LZ4F_cctx*
};

// Decompresses a chunk's records into `out`, which must come out exactly `out_size` bytes.
// Returns "" on success, else what is wrong ("zstd: ...", "lz4: ...", "... the chunk says
// M"). The size claim is checked before `out` grows: against the size the (first) zstd/lz4
// frame header declares, and unless that matches, against kMaxRatio times the input.
inline constexpr std::size_t kMaxRatio = 1024;
std::string decompress(Compression compression, const std::uint8_t* data, std::size_t size,
                       std::size_t out_size, std::vector<std::uint8_t>& out);

}  // namespace teleop::log::mcap
