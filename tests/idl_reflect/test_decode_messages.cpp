// Every VIGOR-DDS message, serialized by its generated type support, decodes field for field from
// the embedded IDL schema alone; truncated or garbage payloads give DecodeError, never a crash.
#include <gtest/gtest.h>

#include <random>
#include <vigor_msgs/idl_schemas.hpp>

#include "serialized.hpp"
#include "vigor/idl_reflect/field_path.hpp"

using namespace vigor::idl_reflect;
using vigor::test::Bytes;

namespace {

const Schema& schema_of(const std::string& type_name) {
  static std::map<std::string, Schema> cache;
  auto it = cache.find(type_name);
  if (it == cache.end()) {
    const auto& text = vigor::msg::idl_schemas().at(type_name);
    it = cache.emplace(type_name, Schema::parse(text, type_name + ".idl")).first;
  }
  return it->second;
}

}  // namespace

TEST(EmbeddedSchemas, EveryOneParsesAndDefinesItsType) {
  ASSERT_FALSE(vigor::msg::idl_schemas().empty());
  for (const auto& [name, text] : vigor::msg::idl_schemas()) {
    SCOPED_TRACE(name);
    const Schema schema = Schema::parse(text, name);
    const Type* type = schema.find(name);
    ASSERT_NE(type, nullptr);
    EXPECT_EQ(type->kind, Type::Kind::kStruct);
    EXPECT_EQ(type->name, name);
  }
}

TEST(EmbeddedSchemas, ConstantsAreEvaluated) {
  const Schema& s = schema_of("vigor::msg::RobotStatus");
  EXPECT_EQ(std::get<int64_t>(*s.constant("vigor::msg::LIMIT_DEADLINE")), 16);
  const Schema& img = schema_of("vigor::msg::ImageFrame");
  EXPECT_EQ(std::get<int64_t>(*img.constant("vigor::msg::IMAGE_FRAME_CAPACITY")), 10027008);
  EXPECT_EQ(img.at("vigor::msg::ImageFrame").members.back().type->bound, 10027008u);
}

TEST(DecodeMessages, EveryCompactTypeDecodesEveryFieldInBothByteOrders) {
  vigor::test::for_each_sample([&](const std::string& name, const auto& sample) {
    SCOPED_TRACE(name);
    const std::string type_name = "vigor::msg::" + name;
    const Schema& schema = schema_of(type_name);
    const Json want = vigor::test::expected(sample);

    const Bytes little = vigor::test::serialize(sample);
    ASSERT_EQ(little[1], 0x01) << "Fast DDS on this host writes little endian";
    EXPECT_EQ(decode(schema, type_name, little), want) << decode(schema, type_name, little).dump();

    const Bytes big = vigor::test::serialize_big_endian(sample);
    ASSERT_EQ(big[1], 0x00);
    EXPECT_EQ(decode(schema, type_name, big), want) << decode(schema, type_name, big).dump();
  });
}

TEST(DecodeMessages, EmptySequencesAndStringsKeepTheLayout) {
  // An empty sequence<double> before double k[9] still aligns k to 8 (Fast CDR 1.0 does).
  vigor::msg::CameraInfo info = vigor::test::sample_camera_info();
  info.d().clear();
  info.distortion_model("");
  const Json got = decode(schema_of("vigor::msg::CameraInfo"), "vigor::msg::CameraInfo",
                          vigor::test::serialize(info));
  EXPECT_EQ(got, vigor::test::expected(info));
  EXPECT_EQ(got["distortion_model"], "");
  EXPECT_EQ(got["k"][2], 319.5);
}

TEST(DecodeMessages, ImageDataIsSummarisedUnlessFull) {
  const auto image = vigor::test::sample_image();
  const Bytes payload = vigor::test::serialize(image);
  const Schema& schema = schema_of("vigor::msg::Image");
  const Json summary = decode(schema, "vigor::msg::Image", payload);
  EXPECT_EQ(summary["data"]["length"], 64 * 48);
  EXPECT_EQ(summary["data"]["head"].size(), 16u);
  EXPECT_EQ(summary["data"]["head"][3], 21);

  DecodeOptions full;
  full.full = true;
  const Json all = decode(schema, "vigor::msg::Image", payload, full);
  ASSERT_TRUE(all["data"].is_array());
  ASSERT_EQ(all["data"].size(), image.data().size());
  for (size_t i = 0; i < image.data().size(); ++i) ASSERT_EQ(all["data"][i], image.data()[i]);
}

TEST(DecodeMessages, PlainImageFrameDecodesWithItsCharArraysAsStrings) {
  auto frame = std::make_unique<vigor::msg::ImageFrame>();
  vigor::test::fill_image_frame(*frame);
  frame->data()[1] = 200;
  const Bytes payload = vigor::test::serialize(*frame);
  ASSERT_GT(payload.size(), 10027008u);
  const Json got = decode(schema_of("vigor::msg::ImageFrame"), "vigor::msg::ImageFrame", payload);
  EXPECT_EQ(got, vigor::test::expected(*frame));
  EXPECT_EQ(got["frame_id"], "camera");
  EXPECT_EQ(got["data"]["head"][1], 200);
  // The tail of the frame is reached without decoding the 10 MB in between.
  const Type& type = schema_of("vigor::msg::ImageFrame").at("vigor::msg::ImageFrame");
  EXPECT_EQ(extract(FieldPath::compile(type, "data[4096]"), payload), 1);
}

TEST(DecodeMessages, EnumValuesCanBeNumbers) {
  DecodeOptions numbers;
  numbers.enum_names = false;
  const Json got = decode(schema_of("vigor::msg::TrackedPose"), "vigor::msg::TrackedPose",
                          vigor::test::serialize(vigor::test::sample_tracked_pose()), numbers);
  EXPECT_EQ(got["status"], 2);
}

TEST(DecodeErrors, EveryTruncationIsAnErrorNamingTheField) {
  vigor::test::for_each_sample([&](const std::string& name, const auto& sample) {
    SCOPED_TRACE(name);
    const std::string type_name = "vigor::msg::" + name;
    const Type& type = schema_of(type_name).at(type_name);
    const Bytes payload = vigor::test::serialize(sample);
    for (size_t n = 0; n < payload.size(); ++n) {
      try {
        decode(type, std::span(payload.data(), n));
        ADD_FAILURE() << "a payload cut to " << n << " of " << payload.size()
                      << " bytes decoded without error";
        return;
      } catch (const DecodeError& e) {
        const std::string what = e.what();
        if (n >= 4) {
          ASSERT_NE(what.find("truncated"), std::string::npos) << what;
          ASSERT_NE(what.find(type_name + "."), std::string::npos) << "names no field: " << what;
        }
      }
    }
  });
}

TEST(DecodeErrors, TruncationMessageNamesFieldAndOffset) {
  const Bytes payload = vigor::test::serialize(vigor::test::sample_tracked_pose());
  const Type& type = schema_of("vigor::msg::TrackedPose").at("vigor::msg::TrackedPose");
  try {
    // Cut inside header.frame_id's characters: "frame_3" + NUL from offset 16.
    decode(type, std::span(payload.data(), 18));
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(),
                 "vigor::msg::TrackedPose.header.frame_id: payload truncated: a string needs 8 "
                 "bytes at offset 16, the payload has 18 bytes");
  }
}

TEST(DecodeErrors, BadEncapsulationIsRefused) {
  const Type& type = schema_of("vigor::msg::VelocityScrew").at("vigor::msg::VelocityScrew");
  Bytes payload = vigor::test::serialize(vigor::test::sample_velocity_screw());
  payload[1] = 0x03;  // PL_CDR little endian
  EXPECT_THROW(decode(type, payload), DecodeError);
  payload[1] = 0x07;  // XCDR2
  EXPECT_THROW(decode(type, payload), DecodeError);
  EXPECT_THROW(decode(type, Bytes{0x00}), DecodeError);
}

TEST(DecodeErrors, HugeSequenceCountIsAnErrorNotAnAllocation) {
  vigor::msg::JointState js = vigor::test::sample_joint_state();
  Bytes payload = vigor::test::serialize(js);
  // header: stamp 8, frame_id "frame_6" (4 + 8), pad to 24, seq 8 → 32; cycle_index → 40;
  // name's count at relative 40, absolute 44.
  const uint32_t huge = 0x7fffffff;
  std::memcpy(payload.data() + 44, &huge, 4);
  const Type& type = schema_of("vigor::msg::JointState").at("vigor::msg::JointState");
  try {
    decode(type, payload);
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("JointState.name: sequence of 2147483647"),
              std::string::npos)
        << e.what();
  }
}

TEST(DecodeErrors, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  int decoded = 0, refused = 0;
  vigor::test::for_each_sample([&](const std::string& name, const auto& sample) {
    const std::string type_name = "vigor::msg::" + name;
    const Type& type = schema_of(type_name).at(type_name);
    Bytes payload = vigor::test::serialize(sample);
    for (int trial = 0; trial < 300; ++trial) {
      Bytes mutated = payload;
      for (int k = 0; k < 4; ++k) mutated[4 + rng() % (mutated.size() - 4)] = rng() & 0xff;
      try {
        decode(type, mutated);
        ++decoded;
      } catch (const DecodeError&) {
        ++refused;
      }
    }
  });
  EXPECT_EQ(decoded + refused, 9 * 300);
}
