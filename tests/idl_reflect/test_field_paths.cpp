// Field paths on real messages: what `vigor topic echo --field` and plots read.
#include <gtest/gtest.h>

#include <vigor_msgs/idl_schemas.hpp>

#include "serialized.hpp"
#include "vigor/idl_reflect/field_path.hpp"

using namespace vigor::idl_reflect;

namespace {

struct Message {
  Schema schema;
  const Type* type;
};

Message message(const std::string& type_name) {
  Message m{Schema::parse(vigor::msg::idl_schemas().at(type_name), type_name), nullptr};
  m.type = &m.schema.at(type_name);
  return m;
}

}  // namespace

TEST(FieldPaths, ReadFieldsOfTrackedPose) {
  const auto sample = vigor::test::sample_tracked_pose();
  const auto payload = vigor::test::serialize(sample);
  const Message m = message("vigor::msg::TrackedPose");
  auto at = [&](const char* path) { return extract(FieldPath::compile(*m.type, path), payload); };
  EXPECT_EQ(at("header.stamp_ns"), sample.header().stamp_ns());
  EXPECT_EQ(at("header.frame_id"), "frame_3");
  EXPECT_EQ(at("translation[2]"), 0.3);
  EXPECT_EQ(at("covariance[35]"), sample.covariance()[35]);
  EXPECT_EQ(at("status"), "TRACKING_LOST");
  EXPECT_EQ(at("reason"), "too few inliers");
  EXPECT_EQ(at("header"), vigor::test::expected(sample.header()));
  EXPECT_EQ(*extract_number(FieldPath::compile(*m.type, "status"), payload), 2.0);
  EXPECT_EQ(*extract_number(FieldPath::compile(*m.type, "quality"), payload), 0.93);
  EXPECT_EQ(*extract_number(FieldPath::compile(*m.type, "header.seq"), payload), 45.0);
}

TEST(FieldPaths, IndexIntoSequencesOfStructsAndStrings) {
  const Message points = message("vigor::msg::ImagePoints");
  const auto ip = vigor::test::serialize(vigor::test::sample_image_points());
  EXPECT_EQ(extract(FieldPath::compile(*points.type, "points[1].u"), ip), 101.25);
  EXPECT_EQ(extract(FieldPath::compile(*points.type, "points[2].valid"), ip), false);
  EXPECT_EQ(extract(FieldPath::compile(*points.type, "points[10].u"), ip), nullptr);
  EXPECT_FALSE(extract_number(FieldPath::compile(*points.type, "points[10].u"), ip));

  const Message joints = message("vigor::msg::JointState");
  const auto js = vigor::test::serialize(vigor::test::sample_joint_state());
  EXPECT_EQ(extract(FieldPath::compile(*joints.type, "name[3]"), js), "j4");
  EXPECT_EQ(extract(FieldPath::compile(*joints.type, "commanded_velocity[5]"), js), 6.0);

  const Message health = message("vigor::msg::Health");
  const auto h = vigor::test::serialize(vigor::test::sample_health());
  EXPECT_EQ(extract(FieldPath::compile(*health.type, "stats[0].key"), h), "fps");
  EXPECT_EQ(extract(FieldPath::compile(*health.type, "uptime_s"), h), 12.5);

  const Message image = message("vigor::msg::Image");
  const auto img = vigor::test::serialize(vigor::test::sample_image());
  EXPECT_EQ(extract(FieldPath::compile(*image.type, "data[5]"), img), 35);
  EXPECT_EQ(extract(FieldPath::compile(*image.type, "data[3071]"), img), (3071 * 7) % 256);
  EXPECT_EQ(extract(FieldPath::compile(*image.type, "data[3072]"), img), nullptr);
}

TEST(FieldPaths, TruncatedPayloadIsAnErrorNotAGuess) {
  const Message m = message("vigor::msg::VelocityScrew");
  const auto payload = vigor::test::serialize(vigor::test::sample_velocity_screw());
  const FieldPath last = FieldPath::compile(*m.type, "joint_state_stamp_ns");
  EXPECT_EQ(extract(last, payload), 1700000000000000777LL);
  EXPECT_THROW(extract(last, std::span(payload.data(), payload.size() - 1)), DecodeError);
}

TEST(FieldPaths, UnknownFieldListsTheFields) {
  const Message m = message("vigor::msg::TrackedPose");
  try {
    FieldPath::compile(*m.type, "header.stamp");
    FAIL();
  } catch (const PathError& e) {
    EXPECT_STREQ(e.what(),
                 "field path 'header.stamp' (at character 8): no field 'stamp' in "
                 "vigor::msg::Header (fields: stamp_ns, frame_id, seq)");
  }
  EXPECT_THROW(FieldPath::compile(*m.type, "translation[3]"), PathError);
  EXPECT_THROW(FieldPath::compile(*m.type, "header[0]"), PathError);
}
