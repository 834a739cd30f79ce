#include "log/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <stdexcept>

namespace teleop::log::mcap {

namespace {

// Chosen by measurement (docs/logging.md): level 1 already gives most of the size gain on
// our CDR samples, higher levels cost writer-thread CPU for a few percent.
constexpr int kZstdLevel = 1;

void check_zstd(std::size_t code, const char* what) {
  if (ZSTD_isError(code)) {
    throw std::runtime_error(std::string("zstd: ") + what + ": " + ZSTD_getErrorName(code));
  }
}

LZ4F_preferences_t lz4_preferences(std::size_t size) {
  LZ4F_preferences_t p{};
  p.frameInfo.contentSize = size;  // lets a reader check the size before decompressing
  p.compressionLevel = 0;          // the fast (default) mode
  p.autoFlush = 1;                 // one call compresses the whole chunk: nothing kept back
  return p;
}

// "" if the frame's declared size allows growing the output to `out_size`: a frame declaring
// more is refused; one declaring less (or nothing) may be followed by more frames, so the
// claim is only held to kMaxRatio times the input.
std::string check_claim(const char* codec, bool known, std::uint64_t declared, std::size_t size,
                        std::size_t out_size) {
  if (known && declared > out_size) {
    return std::string(codec) + ": the frame holds " + std::to_string(declared) +
           " bytes, the chunk says " + std::to_string(out_size);
  }
  if (!(known && declared == out_size) && out_size / kMaxRatio > size) {
    return std::string(codec) + ": the chunk says " + std::to_string(out_size) + " bytes from " +
           std::to_string(size) + " compressed (over " + std::to_string(kMaxRatio) +
           "x) and the frame does not declare them";
  }
  return "";
}

std::string zstd_decompress(const std::uint8_t* data, std::size_t size, std::size_t out_size,
                            std::vector<std::uint8_t>& out) {
  const unsigned long long declared = ZSTD_getFrameContentSize(data, size);
  if (declared == ZSTD_CONTENTSIZE_ERROR) return "zstd: not a zstd frame";
  std::string error = check_claim("zstd", declared != ZSTD_CONTENTSIZE_UNKNOWN, declared, size, out_size);
  if (!error.empty()) return error;
  out.resize(out_size);
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
  if (ZSTD_isError(n)) return std::string("zstd: ") + ZSTD_getErrorName(n);
  if (n != out_size) {
    return "zstd: decompressed to " + std::to_string(n) + " bytes, the chunk says " +
           std::to_string(out_size);
  }
  return "";
}

std::string lz4_frame(LZ4F_dctx* ctx, const std::uint8_t* data, std::size_t size,
                      std::size_t out_size, std::vector<std::uint8_t>& out) {
  LZ4F_frameInfo_t info{};
  std::size_t in_pos = size;
  const std::size_t header = LZ4F_getFrameInfo(ctx, &info, data, &in_pos);
  if (LZ4F_isError(header)) return std::string("lz4: ") + LZ4F_getErrorName(header);
  std::string error = check_claim("lz4", info.contentSize != 0, info.contentSize, size, out_size);
  if (!error.empty()) return error;
  out.resize(out_size);
  std::size_t out_pos = 0, hint = header;
  while (hint != 0) {
    std::size_t in_n = size - in_pos, out_n = out_size - out_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
    in_pos += in_n;
    out_pos += out_n;
    if (LZ4F_isError(hint)) return std::string("lz4: ") + LZ4F_getErrorName(hint);
    if (hint != 0 && in_n == 0 && out_n == 0) {
      // No progress: either the input ended inside the frame or the output is full.
      return in_pos == size ? "lz4: frame truncated"
                            : "lz4: decompresses to more than the chunk's " +
                                  std::to_string(out_size) + " bytes";
    }
  }
  if (in_pos != size) return "lz4: " + std::to_string(size - in_pos) + " bytes after the frame";
  if (out_pos != out_size) {
    return "lz4: decompressed to " + std::to_string(out_pos) + " bytes, the chunk says " +
           std::to_string(out_size);
  }
  return "";
}

std::string lz4_decompress(const std::uint8_t* data, std::size_t size, std::size_t out_size,
                           std::vector<std::uint8_t>& out) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    return "lz4: cannot create a decompression context";
  }
  const std::string error = lz4_frame(ctx, data, size, out_size, out);
  LZ4F_freeDecompressionContext(ctx);
  return error;
}

}  // namespace

std::string_view compression_name(Compression c) noexcept {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "";
}

bool parse_compression(std::string_view name, Compression& out) noexcept {
  if (name.empty() || name == "none") {
    out = Compression::kNone;
  } else if (name == "zstd") {
    out = Compression::kZstd;
  } else if (name == "lz4") {
    out = Compression::kLz4;
  } else {
    return false;
  }
  return true;
}

Compressor::Compressor(Compression compression) : compression_(compression) {
  if (compression_ == Compression::kZstd) {
    ZSTD_CCtx* ctx = ZSTD_createCCtx();
    if (!ctx) throw std::runtime_error("zstd: cannot create a compression context");
    context_ = ctx;
    check_zstd(ZSTD_CCtx_setParameter(ctx, ZSTD_c_compressionLevel, kZstdLevel), "level");
  } else if (compression_ == Compression::kLz4) {
    LZ4F_cctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createCompressionContext(&ctx, LZ4F_VERSION))) {
      throw std::runtime_error("lz4: cannot create a compression context");
    }
    context_ = ctx;
  }
}

Compressor::~Compressor() {
  if (compression_ == Compression::kZstd) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(context_));
  if (compression_ == Compression::kLz4) {
    LZ4F_freeCompressionContext(static_cast<LZ4F_cctx*>(context_));
  }
}

void Compressor::compress(const std::uint8_t* data, std::size_t size,
                          std::vector<std::uint8_t>& out) {
  const std::size_t at = out.size();
  if (compression_ == Compression::kNone) {
    out.insert(out.end(), data, data + size);
  } else if (compression_ == Compression::kZstd) {
    out.resize(at + ZSTD_compressBound(size));
    const std::size_t n = ZSTD_compress2(static_cast<ZSTD_CCtx*>(context_), out.data() + at,
                                         out.size() - at, data, size);
    check_zstd(n, "compress");
    out.resize(at + n);
  } else {
    const LZ4F_preferences_t prefs = lz4_preferences(size);
    // compressUpdate asks for LZ4F_compressBound (which includes the frame end), Begin for a header.
    out.resize(at + LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(size, &prefs));
    auto* ctx = static_cast<LZ4F_cctx*>(context_);
    std::size_t n = 0;
    auto step = [&](std::size_t code) {
      if (LZ4F_isError(code)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(code));
      n += code;
    };
    // The streaming calls (stable API) on the kept context: one frame per chunk.
    step(LZ4F_compressBegin(ctx, out.data() + at, out.size() - at, &prefs));
    step(LZ4F_compressUpdate(ctx, out.data() + at + n, out.size() - at - n, data, size, nullptr));
    step(LZ4F_compressEnd(ctx, out.data() + at + n, out.size() - at - n, nullptr));
    out.resize(at + n);
  }
}

std::string decompress(Compression compression, const std::uint8_t* data, std::size_t size,
                       std::size_t out_size, std::vector<std::uint8_t>& out) {
  switch (compression) {
    case Compression::kZstd: return zstd_decompress(data, size, out_size, out);
    case Compression::kLz4: return lz4_decompress(data, size, out_size, out);
    case Compression::kNone: break;
  }
  if (size != out_size) {
    return "uncompressed chunk holds " + std::to_string(size) + " bytes, the chunk says " +
           std::to_string(out_size);
  }
  out.assign(data, data + size);
  return "";
}

}  // namespace teleop::log::mcap
