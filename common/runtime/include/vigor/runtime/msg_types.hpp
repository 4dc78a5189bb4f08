#pragma once
// Maps each generated message type to its Fast DDS type support, so that Publisher<Msg> and
// Subscriber<Msg> need one template argument.
#include <vigor_msgs/CameraInfoPubSubTypes.h>
#include <vigor_msgs/HealthPubSubTypes.h>
#include <vigor_msgs/ImagePointsPubSubTypes.h>
#include <vigor_msgs/ImagePubSubTypes.h>
#include <vigor_msgs/JointStatePubSubTypes.h>
#include <vigor_msgs/OperatorCommandPubSubTypes.h>
#include <vigor_msgs/RobotStatusPubSubTypes.h>
#include <vigor_msgs/TrackedPosePubSubTypes.h>
#include <vigor_msgs/VelocityScrewPubSubTypes.h>

namespace vigor::runtime {

template <class Msg>
struct TypeSupportOf;

#define VIGOR_TYPE_SUPPORT(T)                  \
  template <>                                  \
  struct TypeSupportOf<vigor::msg::T> {        \
    using type = vigor::msg::T##PubSubType;    \
  };
VIGOR_TYPE_SUPPORT(Image)
VIGOR_TYPE_SUPPORT(ImageFrame)
VIGOR_TYPE_SUPPORT(CameraInfo)
VIGOR_TYPE_SUPPORT(TrackedPose)
VIGOR_TYPE_SUPPORT(ImagePoints)
VIGOR_TYPE_SUPPORT(VelocityScrew)
VIGOR_TYPE_SUPPORT(JointState)
VIGOR_TYPE_SUPPORT(RobotStatus)
VIGOR_TYPE_SUPPORT(Health)
VIGOR_TYPE_SUPPORT(OperatorCommand)
#undef VIGOR_TYPE_SUPPORT

}  // namespace vigor::runtime
