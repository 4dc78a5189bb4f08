// Raw DDS access against the real generated types: discovery sees typed endpoints with their QoS
// and participant names; raw readers receive exactly the bytes a typed writer serialized; a raw
// writer's bytes reach a typed reader unchanged.
#include <gtest/gtest.h>

#include <mutex>
#include <vigor_msgs/idl_schemas.hpp>

#include "roundtrip_types.hpp"
#include "serialized.hpp"
#include "vigor/dds_raw/raw_publisher.hpp"
#include "vigor/dds_raw/raw_subscriber.hpp"
#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/idl_reflect/decode.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;
using runtime::QosKind;
using vigor::test::eventually;

namespace {

runtime::ParticipantOptions options(const std::string& name) {
  return runtime::ParticipantOptions{name, vigor::test::domain_id(), "", "vigor_participant"};
}

// Collects what a RawSubscriber hands over.
struct Received {
  std::mutex mutex;
  std::vector<std::vector<uint8_t>> payloads;
  std::vector<dds_raw::RawSampleInfo> infos;

  dds_raw::RawSubscriber::Handler handler() {
    return [this](std::span<const uint8_t> p, const dds_raw::RawSampleInfo& info) {
      std::lock_guard lock(mutex);
      payloads.emplace_back(p.begin(), p.end());
      infos.push_back(info);
    };
  }
  size_t count() {
    std::lock_guard lock(mutex);
    return payloads.size();
  }
};

// The received payload is the serialized one, plus at most 3 zero bytes of RTPS padding.
void expect_same_bytes(const std::vector<uint8_t>& got, const std::vector<uint8_t>& sent) {
  ASSERT_GE(got.size(), sent.size());
  ASSERT_LE(got.size(), sent.size() + 3);
  EXPECT_TRUE(std::equal(sent.begin(), sent.end(), got.begin()));
  for (size_t i = sent.size(); i < got.size(); ++i) EXPECT_EQ(got[i], 0) << "padding byte " << i;
}

}  // namespace

TEST(TopicGraph, SeesTypedEndpointsWithQosAndParticipantNames) {
  runtime::Participant peer(options("typed_peer"));
  runtime::Publisher<msg::TrackedPose> pose(peer, "rt/graph/pose", QosKind::kState);
  runtime::Publisher<msg::Image> image(peer, "rt/graph/image", QosKind::kImage);
  runtime::Publisher<msg::RobotStatus> status(peer, "rt/graph/status", QosKind::kLatched);
  runtime::Subscriber<msg::VelocityScrew> screw(
      peer, "rt/graph/screw", QosKind::kCommand, [](const auto&, const auto&) {},
      std::chrono::milliseconds(20));

  dds_raw::TopicGraph graph(options("graph_under_test"));
  ASSERT_TRUE(eventually([&] {
    auto t = graph.topic("rt/graph/screw");
    return graph.topic("rt/graph/pose") && graph.topic("rt/graph/image") &&
           graph.topic("rt/graph/status") && t && !t->readers.front().participant_name.empty();
  })) << "not everything discovered";

  const auto p = *graph.topic("rt/graph/pose");
  EXPECT_EQ(p.type_name, "vigor::msg::TrackedPose");
  ASSERT_EQ(p.writers.size(), 1u);
  EXPECT_TRUE(p.readers.empty());
  EXPECT_EQ(p.writers[0].participant_name, "typed_peer");
  EXPECT_TRUE(p.writers[0].reliable);
  EXPECT_EQ(p.writers[0].durability, dds_raw::Durability::kVolatile);
  EXPECT_FALSE(p.type_conflict);

  EXPECT_FALSE(graph.topic("rt/graph/image")->writers[0].reliable);
  EXPECT_EQ(graph.topic("rt/graph/status")->writers[0].durability,
            dds_raw::Durability::kTransientLocal);
  const auto s = *graph.topic("rt/graph/screw");
  EXPECT_EQ(s.type_name, "vigor::msg::VelocityScrew");
  ASSERT_EQ(s.readers.size(), 1u);
  EXPECT_TRUE(s.writers.empty());
  EXPECT_EQ(s.readers[0].deadline_ns, 20000000);
  EXPECT_EQ(s.readers[0].qos_summary(), "reliable volatile deadline=20ms");

  // The graph's own reader is not listed.
  Received received;
  dds_raw::RawSubscriber own(graph.participant(), p, received.handler());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(graph.topic("rt/graph/pose")->readers.empty());

  const auto names = graph.topics();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end(),
                             [](const auto& a, const auto& b) { return a.name < b.name; }));

  // A writer that goes away leaves the graph.
  const uint64_t before = graph.generation();
  {
    runtime::Publisher<msg::JointState> joints(peer, "rt/graph/joints", QosKind::kState);
    ASSERT_TRUE(eventually([&] { return graph.topic("rt/graph/joints").has_value(); }));
  }
  ASSERT_TRUE(eventually([&] { return !graph.topic("rt/graph/joints").has_value(); }));
  EXPECT_GT(graph.generation(), before);
}

TEST(RawSubscriber, ReceivesExactlyTheSerializedBytesOfEveryType) {
  runtime::Participant peer(options("typed_writer"));
  dds_raw::TopicGraph graph(options("raw_reader"));
  vigor::test::for_each_sample([&](const std::string& name, const auto& sample) {
    SCOPED_TRACE(name);
    using Msg = std::decay_t<decltype(sample)>;
    const std::string topic = "rt/raw/" + name;
    runtime::Publisher<Msg> pub(peer, topic, name == "Image" ? QosKind::kImage : QosKind::kState);
    const auto info = graph.wait_for_writer(topic, std::chrono::seconds(10));
    ASSERT_TRUE(info.has_value());
    Received received;
    dds_raw::RawSubscriber sub(graph.participant(), *info, received.handler());
    EXPECT_EQ(sub.type_name(), "vigor::msg::" + name);
    ASSERT_TRUE(eventually([&] { return sub.matched() > 0 && pub.matched() > 0; }));
    ASSERT_TRUE(eventually([&] {
      pub.publish(sample);
      return received.count() > 0;
    }));
    std::lock_guard lock(received.mutex);
    const auto sent = vigor::test::serialize(sample);
    expect_same_bytes(received.payloads[0], sent);
    const auto schema =
        idl_reflect::Schema::parse(msg::idl_schemas().at(sub.type_name()), sub.type_name());
    EXPECT_EQ(idl_reflect::decode(schema, sub.type_name(), received.payloads[0]),
              vigor::test::expected(sample));
    const auto& meta = received.infos[0];
    EXPECT_GT(meta.source_timestamp_ns, 1600000000000000000LL);
    EXPECT_GE(meta.reception_timestamp_ns, meta.source_timestamp_ns);
    EXPECT_GE(meta.writer_sequence, 1u);
  });
}

TEST(RawSubscriber, ChoosesQosTheWritersAccept) {
  runtime::Participant peer(options("qos_writer"));
  dds_raw::TopicGraph graph(options("qos_reader"));

  // Best-effort writer: a reliable reader would never match it.
  runtime::Publisher<msg::Image> image(peer, "rt/qos/image", QosKind::kImage);
  const auto image_topic = *graph.wait_for_writer("rt/qos/image", std::chrono::seconds(10));
  const auto image_qos = dds_raw::compatible_reader_qos(image_topic);
  EXPECT_EQ(image_qos.reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(image_qos.durability().kind, eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);

  // Transient-local writer: a late reader gets the sample written before it existed.
  runtime::Publisher<msg::RobotStatus> status(peer, "rt/qos/status", QosKind::kLatched);
  status.publish(vigor::test::sample_robot_status());
  const auto status_topic = *graph.wait_for_writer("rt/qos/status", std::chrono::seconds(10));
  const auto status_qos = dds_raw::compatible_reader_qos(status_topic);
  EXPECT_EQ(status_qos.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(status_qos.durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  Received late;
  dds_raw::RawSubscriber sub(graph.participant(), status_topic, late.handler());
  ASSERT_TRUE(eventually([&] { return late.count() == 1; })) << "latched sample not replayed";
  std::lock_guard lock(late.mutex);
  expect_same_bytes(late.payloads[0], vigor::test::serialize(vigor::test::sample_robot_status()));
  EXPECT_EQ(sub.incompatible(), 0u);
}

TEST(RawSubscriber, ReadsThePlainImageFrameThroughTheTransport) {
  runtime::Participant peer(options("frame_writer"));
  dds_raw::TopicGraph graph(options("frame_reader"));
  runtime::Publisher<msg::ImageFrame> frames(peer, "rt/raw/frame", QosKind::kImageFrame);
  const auto topic = *graph.wait_for_writer("rt/raw/frame", std::chrono::seconds(10));
  Received received;
  dds_raw::RawReaderOptions keep_two;
  keep_two.history_depth = 2;
  dds_raw::RawSubscriber sub(graph.participant(), topic, received.handler(), keep_two);
  ASSERT_TRUE(eventually([&] { return sub.matched() > 0; }));
  ASSERT_TRUE(eventually(
      [&] {
        if (auto* f = frames.loan()) {
          vigor::test::fill_image_frame(*f);
          frames.publish_loan(f);
        }
        return received.count() > 0;
      },
      std::chrono::seconds(20)));
  std::lock_guard lock(received.mutex);
  const auto schema = idl_reflect::Schema::parse(msg::idl_schemas().at("vigor::msg::ImageFrame"));
  const auto frame = idl_reflect::decode(schema, "vigor::msg::ImageFrame", received.payloads[0]);
  EXPECT_EQ(frame["frame_id"], "camera");
  EXPECT_EQ(frame["width"], 2448);
  EXPECT_EQ(frame["data"]["length"], 10027008);
}

TEST(RawPublisher, RepublishesBytesATypedReaderReceivesUnchanged) {
  dds_raw::TopicGraph graph(options("replayer"));
  runtime::Participant peer(options("typed_reader"));
  std::mutex mutex;
  std::optional<msg::TrackedPose> got;
  runtime::SampleMeta got_meta;
  runtime::Subscriber<msg::TrackedPose> sub(
      peer, "rt/replay/pose", QosKind::kState,
      [&](const msg::TrackedPose& m, const runtime::SampleMeta& meta) {
        std::lock_guard lock(mutex);
        got = m;
        got_meta = meta;
      });
  dds_raw::EndpointInfo original;  // as recorded: reliable, volatile
  dds_raw::RawPublisher pub(graph.participant(), "rt/replay/pose", "vigor::msg::TrackedPose",
                        dds_raw::writer_qos_like(original));
  ASSERT_TRUE(eventually([&] { return pub.matched() > 0 && sub.matched() > 0; }));
  const auto sample = vigor::test::sample_tracked_pose();
  const auto bytes = vigor::test::serialize(sample);
  const int64_t recorded_stamp = 1700000000123456789LL;
  ASSERT_TRUE(eventually([&] {
    pub.publish(bytes, recorded_stamp);
    std::lock_guard lock(mutex);
    return got.has_value();
  }));
  std::lock_guard lock(mutex);
  EXPECT_TRUE(*got == sample);
  EXPECT_EQ(got_meta.source_timestamp_ns, recorded_stamp);
}

TEST(RawTopic, RefusesToMixTypedAndRawSupportInOneParticipant) {
  runtime::Participant participant(options("mixed"));
  runtime::Publisher<msg::TrackedPose> typed(participant, "rt/mixed/a", QosKind::kState);
  EXPECT_THROW(dds_raw::raw_topic(participant, "rt/mixed/b", "vigor::msg::TrackedPose", false),
               runtime::DdsError);
  dds_raw::raw_topic(participant, "rt/mixed/c", "vigor::msg::Health", false);
  EXPECT_THROW(dds_raw::raw_topic(participant, "rt/mixed/c", "vigor::msg::Image", false),
               runtime::DdsError);
}
