// Fuzz target: the Fast DDS backend's deserialize path on raw payloads (what a rogue or
// broken writer can put on the wire), i.e. transport/fastdds/fastdds_types.hpp's safe
// TopicDataTypes over the fastddsgen code and fastcdr, then conversion to the plain structs
// and safety::check.
//
// Input: byte 0 picks the type (bits 0-1: Reference, Feedback, VehicleState, Ping); the rest
// is the serialized payload, encapsulation header included.
// Oracles besides the sanitizers:
//   * deserialize never throws (the safe type must catch everything) and its per-thread
//     record counts exactly the failures;
//   * differential against the project's own decoder (log/cdr.hpp), which reads the same
//     XCDR1 layout: a payload ours accepts, Fast DDS accepts with bit-identical fields; a
//     CDR_LE payload Fast DDS accepts, ours accepts too unless it has more than 7 trailing
//     bytes (ours is stricter there, by design).

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fuzz_support.hpp"
#include "log/cdr.hpp"
#include "safety/validation.hpp"
#include "transport/fastdds/fastdds_types.hpp"

namespace teleop::fuzz {
namespace {

namespace fd = transport::fastdds;

template <class Plain>
std::array<std::uint8_t, 512> encoded(const Plain& sample, std::size_t& n) {
  std::array<std::uint8_t, 512> bytes{};
  n = log::cdr::encode(sample, bytes.data(), bytes.size());
  return bytes;
}

template <class Plain>
void run(const std::uint8_t* data, std::size_t size) {
  using Types = fd::DdsTypes<Plain>;
  static typename Types::TopicType topic_type;  // constructing one per input costs more than the decode

  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);

  typename Types::Generated generated{};
  auto& record = fd::deserialize_record();
  record = fd::DeserializeRecord{};
  bool dds_ok = false;
  try {
    dds_ok = topic_type.deserialize(&payload, &generated);
  } catch (...) {
    finding("SafePubSubType::deserialize let an exception escape");
  }
  if (record.last_ok != dds_ok || record.failures != (dds_ok ? 0 : 1))
    finding("deserialize record (last_ok=%d failures=%d) disagrees with the result %d",
            record.last_ok, record.failures, dds_ok);

  Plain from_dds{};
  if (dds_ok) {
    fd::from_dds(generated, from_dds);
    if constexpr (!std::is_same_v<Plain, msgs::Ping>) {
      if constexpr (std::is_same_v<Plain, msgs::Reference>) {
        (void)safety::check(from_dds, kVehicleId, safety::ReferenceLimits{});
      } else if constexpr (std::is_same_v<Plain, msgs::Feedback>) {
        (void)safety::check(from_dds, kVehicleId, safety::FeedbackLimits{});
      } else {
        (void)safety::check(from_dds, kVehicleId, safety::StateLimits{});
      }
    }
  }

  Plain ours{};
  std::string error;
  const bool ours_ok = log::cdr::decode(data, size, ours, error);
  if (ours_ok) {
    if (!dds_ok) finding("our decoder accepts this payload, Fast DDS rejects it");
    std::size_t n_ours = 0, n_dds = 0;
    const auto a = encoded(ours, n_ours);
    const auto b = encoded(from_dds, n_dds);
    if (n_ours != n_dds || std::memcmp(a.data(), b.data(), n_ours) != 0)
      finding("our decoder and Fast DDS read different values from the same payload");
  } else if (dds_ok && size >= 2 && data[0] == 0x00 && data[1] == 0x01 &&
             size <= log::cdr::encoded_size<Plain>() + 7) {
    finding("Fast DDS accepts this CDR_LE payload, our decoder rejects it: %s", error.c_str());
  }
}

}  // namespace
}  // namespace teleop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleop;
  if (size < 1) return 0;
  switch (data[0] & 3u) {
    case 0: fuzz::run<msgs::Reference>(data + 1, size - 1); break;
    case 1: fuzz::run<msgs::Feedback>(data + 1, size - 1); break;
    case 2: fuzz::run<msgs::VehicleState>(data + 1, size - 1); break;
    default: fuzz::run<msgs::Ping>(data + 1, size - 1); break;
  }
  return 0;
}
