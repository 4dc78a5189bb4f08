#pragma once
// The message types every round-trip test covers, and a distinctive sample of each.
#include <cstring>
#include <string>

#include "vigor/runtime/msg_types.hpp"

namespace vigor::test {

inline void fill(vigor::msg::Header& h, int salt) {
  h.stamp_ns(1700000000123456789LL + salt);
  h.frame_id("frame_" + std::to_string(salt));
  h.seq(42u + static_cast<unsigned>(salt));
}

inline vigor::msg::Image sample_image() {
  vigor::msg::Image m;
  fill(m.header(), 1);
  m.width(64);
  m.height(48);
  m.encoding("mono8");
  m.step(64);
  m.data().resize(64 * 48);
  for (size_t i = 0; i < m.data().size(); ++i) m.data()[i] = static_cast<uint8_t>(i * 7);
  return m;
}

inline void fill_image_frame(vigor::msg::ImageFrame& m) {
  m.stamp_ns(1700000000000000777LL);
  m.seq(99);
  std::strncpy(m.frame_id().data(), "camera", m.frame_id().size());
  m.width(2448);
  m.height(2048);
  std::strncpy(m.encoding().data(), "mono8", m.encoding().size());
  m.step(2448);
  m.data_size(2448 * 2048);
  for (size_t i = 0; i < m.data_size(); i += 4096) m.data()[i] = static_cast<uint8_t>(i / 4096);
}

inline vigor::msg::CameraInfo sample_camera_info() {
  vigor::msg::CameraInfo m;
  fill(m.header(), 2);
  m.width(640);
  m.height(480);
  m.distortion_model("plumb_bob");
  m.d({-0.1, 0.01, 0.001, -0.002, 0.0005});
  m.k({800, 0, 319.5, 0, 801, 239.5, 0, 0, 1});
  m.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.p({800, 0, 319.5, 0, 0, 801, 239.5, 0, 0, 0, 1, 0});
  return m;
}

inline vigor::msg::TrackedPose sample_tracked_pose() {
  vigor::msg::TrackedPose m;
  fill(m.header(), 3);
  m.child_frame_id("ship_part");
  m.image_seq(1234);
  m.translation({0.01, -0.02, 0.3});
  m.rotation({0.0, 0.0, 0.38268343236, 0.92387953251});
  for (int i = 0; i < 36; ++i) m.covariance()[i] = i * 1e-6;
  m.nodes_sampled(400);
  m.nodes_matched(380);
  m.residual_px(0.42);
  m.quality(0.93);
  m.status(vigor::msg::TRACKING_LOST);
  m.reason("too few inliers");
  return m;
}

inline vigor::msg::ImagePoints sample_image_points() {
  vigor::msg::ImagePoints m;
  fill(m.header(), 4);
  m.camera_id("left");
  m.image_seq(77);
  for (unsigned i = 0; i < 4; ++i) {
    vigor::msg::ImagePoint p;
    p.id(i);
    p.u(100.25 + i);
    p.v(200.5 - i);
    p.valid(i != 2);
    p.sigma(0.03 * i);
    m.points().push_back(p);
  }
  return m;
}

inline vigor::msg::VelocityScrew sample_velocity_screw() {
  vigor::msg::VelocityScrew m;
  fill(m.header(), 5);
  m.header().frame_id("camera");
  m.linear({0.01, -0.02, 0.03});
  m.angular({-0.1, 0.2, -0.3});
  m.source_image_stamp_ns(1700000000000000001LL);
  m.source_image_seq(555);
  m.joint_state_stamp_ns(1700000000000000777LL);
  return m;
}

inline vigor::msg::JointState sample_joint_state() {
  vigor::msg::JointState m;
  fill(m.header(), 6);
  m.cycle_index(987654321);
  // As robot_gateway publishes it: the arm, then the turntable, one entry per name everywhere.
  m.name({"j1", "j2", "j3", "j4", "j5", "j6", "turntable"});
  m.position({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7});
  m.velocity({-0.1, -0.2, -0.3, -0.4, -0.5, -0.6, 0.0});
  m.commanded_velocity({1, 2, 3, 4, 5, 6, 0});
  return m;
}

inline vigor::msg::RobotStatus sample_robot_status() {
  vigor::msg::RobotStatus m;
  fill(m.header(), 7);
  m.mode(vigor::msg::ROBOT_FAULT);
  m.controller_connected(true);
  m.active_limits(vigor::msg::LIMIT_DEADLINE | vigor::msg::LIMIT_VELOCITY);
  m.fault_code(3);
  m.stop_reason("command deadline missed");
  m.jacobian_condition(12.5);
  m.command_age_ms(101.5);
  m.commands_refused(2);
  return m;
}

inline vigor::msg::Health sample_health() {
  vigor::msg::Health m;
  fill(m.header(), 8);
  m.name("edge_tracker");
  m.pid(4242);
  m.severity(vigor::msg::HEALTH_WARNING);
  m.message("residual high");
  m.uptime_s(12.5);
  vigor::msg::KeyValue kv;
  kv.key("fps");
  kv.value(25.0);
  m.stats().push_back(kv);
  return m;
}

inline vigor::msg::OperatorCommand sample_operator_command() {
  vigor::msg::OperatorCommand m;
  fill(m.header(), 9);
  m.target("robot_gateway");
  m.action(vigor::msg::OP_MOVE_TO);
  m.values({0, -0.5, 1.0, 0, 0.7, 0});
  m.text("home");
  m.issuer("test");
  return m;
}

// Calls f.template operator()<Msg>(name, sample) for every compact type.
template <class F>
void for_each_sample(F&& f) {
  f("Image", sample_image());
  f("CameraInfo", sample_camera_info());
  f("TrackedPose", sample_tracked_pose());
  f("ImagePoints", sample_image_points());
  f("VelocityScrew", sample_velocity_screw());
  f("JointState", sample_joint_state());
  f("RobotStatus", sample_robot_status());
  f("Health", sample_health());
  f("OperatorCommand", sample_operator_command());
}

}  // namespace vigor::test
