#pragma once
// Topics and rates shared by the stall test's publisher (the test) and its subscriber process.
#include <chrono>

namespace vigor::test::qos {

inline constexpr const char* kCommandTopic = "qos/command";  // VelocityScrew, QosKind::kCommand
inline constexpr const char* kStateTopic = "qos/state";      // VelocityScrew, QosKind::kState
inline constexpr const char* kFrameTopic = "qos/frame";      // ImageFrame, QosKind::kImageFrame
inline constexpr const char* kImageTopic = "qos/image";      // Image, QosKind::kImage

inline constexpr double kScrewRateHz = 250.0;  // the robot link's command rate
inline constexpr double kFrameRateHz = 100.0;
// The compact 5 MP stream a recorder reads, at the camera's rate.
inline constexpr double kImageRateHz = 25.0;
inline constexpr unsigned kImageWidth = 2448;
inline constexpr unsigned kImageHeight = 2048;

// DEADLINE matches when offered <= requested (FIELD-NOTES): the writer promises 50 ms, the
// reader asks for 100 ms.
inline constexpr std::chrono::milliseconds kCommandOfferedDeadline{50};
inline constexpr std::chrono::milliseconds kCommandRequestedDeadline{100};

}  // namespace vigor::test::qos
