#pragma once
// Errors raised while opening or configuring a GigE Vision camera. Each message names what was
// asked for (the device identifier, or the feature and the value) and what Aravis answered.

#include <stdexcept>
#include <string>

namespace vigor::camera_gige {

// The camera could not be found or opened.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A GenICam feature could not be read or set: the message names the feature and the value.
class FeatureError : public std::runtime_error {
 public:
  FeatureError(std::string feature, std::string value, const std::string& reason)
      : std::runtime_error("feature '" + feature + "'" +
                           (value.empty() ? "" : " = '" + value + "'") + ": " + reason),
        feature_(std::move(feature)),
        value_(std::move(value)) {}

  const std::string& feature() const { return feature_; }
  const std::string& value() const { return value_; }

 private:
  std::string feature_;
  std::string value_;
};

}  // namespace vigor::camera_gige
