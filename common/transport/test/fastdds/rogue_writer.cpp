// dds_rogue_writer: joins a DDS domain as a separate process and publishes malformed payloads
// on a topic under a real type name, to prove that a subscriber of either backend survives
// them, takes none and counts them as rejected.
//
//   dds_rogue_writer --domain N --topic T --mode bad-encapsulation|truncated|garbage
//                    --count K --go-file PATH [--valid-after V] [--type-name teleop_msgs::Reference]
//                    [--best-effort] [--deadline-ms D] [--match-timeout-ms 10000] [--seed S]
//                    [--ack-timeout-ms 10000]
//
// Modes (the type is always written as raw bytes; the payload starts with the 4-byte CDR
// encapsulation header):
//   bad-encapsulation  a correctly serialized Reference whose encapsulation kind is invalid
//   truncated          a correctly serialized Reference cut to half its length
//   garbage            random bytes of random length (1 .. full size), first byte forced
//                      non-zero so no sample can happen to be a decodable CDR stream (random
//                      bytes that decode are valid samples, the application's validation's job)
// --go-file PATH (required): once its writer has matched, waits (within --match-timeout-ms)
// until PATH exists before writing: the caller creates it when its reader has matched this
// writer (its own view), so no sample meets a reader that does not know the writer yet.
// --ack-timeout-ms: how long a reliable writer waits for every sample to be acknowledged.
// --valid-after V then publishes V well-formed Reference samples, sequence numbers 1001..,
// vehicle_id 77, so the test can check that the subscriber still accepts data afterwards.
//
// Transport: the loopback test profile (UDPv4 on 127.0.0.1, unicast peers), which also reaches
// Cyclone participants configured with peers 127.0.0.1. Exit status: 0 ok (and, when
// reliable, every sample acknowledged), 2 bad usage, 3 no subscriber matched (or no go file)
// in time, 4 setup failure, 5 not acknowledged in time.

#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fastdds_loopback.hpp"
#include "teleop_msgsPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

struct RawSample {
  std::vector<std::uint8_t> bytes;
};

// A TopicDataType that writes its sample's bytes verbatim as the serialized payload.
class RawBytesType final : public fdds::TopicDataType {
 public:
  explicit RawBytesType(const std::string& type_name) {
    setName(type_name.c_str());
    m_typeSize = 4096;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& s = *static_cast<RawSample*>(data);
    if (s.bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
    payload->length = static_cast<std::uint32_t>(s.bytes.size());
    return true;
  }
  bool deserialize(SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

std::vector<std::uint8_t> valid_reference(std::uint64_t sequence) {
  teleop_msgs::Reference ref;
  ref.header().vehicle_id(77);
  ref.header().sequence_number(sequence);
  ref.header().stamp_ns(static_cast<std::int64_t>(sequence) * 1000);
  ref.p_WSref({1.0, 2.0, 3.0});
  ref.q_WSref({1.0, 0.0, 0.0, 0.0});
  ref.mode(1);
  ref.anchor_id(5);
  teleop_msgs::ReferencePubSubType type;
  SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&ref, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

void usage() {
  std::fprintf(stderr,
               "usage: dds_rogue_writer --domain N --topic T "
               "--mode bad-encapsulation|truncated|garbage --count K --go-file PATH [--valid-after V]\n"
               "       [--type-name NAME] [--best-effort] [--deadline-ms D] [--match-timeout-ms MS] [--seed S]\n"
               "       [--ack-timeout-ms MS]\n");
}

class MatchListener final : public fdds::DataWriterListener {};

// The writer has matched the reader; the reader must have matched this writer too, or it
// would discard the first samples as coming from an unknown writer. The caller says so by
// creating the go file (0, or 3 when it never does within `timeout_ms`).
int await_go(const std::string& go_file, long timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  struct stat st {};
  while (::stat(go_file.c_str(), &st) != 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "dds_rogue_writer: no go file %s within %ld ms\n", go_file.c_str(), timeout_ms);
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // poll interval of the bounded wait
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string topic_name;
  std::string mode;
  std::string type_name = "teleop_msgs::Reference";
  long count = 1;
  long valid_after = 0;
  bool reliable = true;
  long match_timeout_ms = 10000;
  long ack_timeout_ms = 10000;
  long deadline_ms = 0;  // offered deadline, 0 = none (a reader requesting one would not match)
  unsigned seed = 1;
  std::string go_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "dds_rogue_writer: %s needs a value\n", what);
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--domain") domain = std::stoi(value("--domain"));
      else if (a == "--topic") topic_name = value("--topic");
      else if (a == "--mode") mode = value("--mode");
      else if (a == "--count") count = std::stol(value("--count"));
      else if (a == "--valid-after") valid_after = std::stol(value("--valid-after"));
      else if (a == "--type-name") type_name = value("--type-name");
      else if (a == "--best-effort") reliable = false;
      else if (a == "--match-timeout-ms") match_timeout_ms = std::stol(value("--match-timeout-ms"));
      else if (a == "--deadline-ms") deadline_ms = std::stol(value("--deadline-ms"));
      else if (a == "--ack-timeout-ms") ack_timeout_ms = std::stol(value("--ack-timeout-ms"));
      else if (a == "--go-file") go_file = value("--go-file");
      else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(value("--seed")));
      else {
        std::fprintf(stderr, "dds_rogue_writer: unknown argument '%s'\n", a.c_str());
        usage();
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "dds_rogue_writer: bad number for '%s'\n", a.c_str());
      return 2;
    }
  }
  if (domain < 0 || domain > 232 || topic_name.empty() || count < 0 || valid_after < 0 || deadline_ms < 0 ||
      ack_timeout_ms < 0 || go_file.empty() ||
      (mode != "bad-encapsulation" && mode != "truncated" && mode != "garbage")) {
    std::fprintf(stderr, "dds_rogue_writer: need --domain 0..232, --topic, a valid --mode and --go-file\n");
    usage();
    return 2;
  }

  const std::vector<std::uint8_t> good = valid_reference(1);
  if (good.size() < 8) {
    std::fprintf(stderr, "dds_rogue_writer: cannot serialize the template Reference\n");
    return 4;
  }
  std::mt19937 rng(seed);
  std::vector<RawSample> samples;
  for (long k = 0; k < count; ++k) {
    RawSample s;
    if (mode == "bad-encapsulation") {
      s.bytes = good;
      s.bytes[1] = 0x42;  // kind must be 0..3 (CDR/PL_CDR, BE/LE)
    } else if (mode == "truncated") {
      s.bytes.assign(good.begin(), good.begin() + static_cast<long>(good.size() / 2));
    } else {
      std::uniform_int_distribution<std::size_t> len(1, good.size());
      std::uniform_int_distribution<int> byte(0, 255);
      s.bytes.resize(len(rng));
      for (auto& b : s.bytes) b = static_cast<std::uint8_t>(byte(rng));
      if (s.bytes[0] == 0) s.bytes[0] = 0xA5;
    }
    samples.push_back(std::move(s));
  }
  for (long k = 0; k < valid_after; ++k) samples.push_back(RawSample{valid_reference(1001 + k)});

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* participant = factory->create_participant(
      domain, teleop::transport::fastdds_test::loopback_participant_qos("rogue_writer"), nullptr,
      fdds::StatusMask::none());
  if (!participant) {
    std::fprintf(stderr, "dds_rogue_writer: cannot create participant on domain %d\n", domain);
    return 4;
  }
  int status = 0;
  fdds::TypeSupport type(new RawBytesType(type_name));
  fdds::Topic* topic = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
  MatchListener listener;  // Fast DDS 2.9.1: always give a writer a listener
  if (type.register_type(participant) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK ||
      !(topic = participant->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT)) ||
      !(publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT))) {
    std::fprintf(stderr, "dds_rogue_writer: cannot create topic '%s'\n", topic_name.c_str());
    status = 4;
  } else {
    fdds::DataWriterQos wq = publisher->get_default_datawriter_qos();
    wq.reliability().kind =
        reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    wq.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50000000);
    wq.data_sharing().off();
    if (deadline_ms > 0)
      wq.deadline().period = eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(deadline_ms / 1000),
                                                            static_cast<std::uint32_t>((deadline_ms % 1000) * 1000000));
    writer = publisher->create_datawriter(topic, wq, &listener, fdds::StatusMask::all());
    if (!writer) {
      std::fprintf(stderr, "dds_rogue_writer: cannot create DataWriter on '%s'\n",
                   topic_name.c_str());
      status = 4;
    }
  }
  if (status == 0) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(match_timeout_ms);
    fdds::PublicationMatchedStatus matched;
    for (;;) {
      writer->get_publication_matched_status(matched);
      if (matched.current_count > 0 || std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // poll interval of the bounded wait
    }
    if (matched.current_count == 0) {
      std::fprintf(stderr, "dds_rogue_writer: no subscriber matched on '%s' within %ld ms\n",
                   topic_name.c_str(), match_timeout_ms);
      status = 3;
    }
  }
  if (status == 0) status = await_go(go_file, match_timeout_ms);
  if (status == 0) {
    for (auto& s : samples) {
      if (!writer->write(&s)) std::fprintf(stderr, "dds_rogue_writer: write refused\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // stimulus: the bad stream's pace
    }
    if (reliable &&
        writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ack_timeout_ms / 1000),
                                                                        static_cast<std::uint32_t>((ack_timeout_ms % 1000) * 1000000))) !=
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "dds_rogue_writer: samples not acknowledged within %ld ms\n", ack_timeout_ms);
      status = 5;
    }
    std::printf("dds_rogue_writer: wrote %ld %s + %ld valid samples on '%s'\n", count,
                mode.c_str(), valid_after, topic_name.c_str());
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
