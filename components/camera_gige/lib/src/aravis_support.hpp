#pragma once
// Small RAII and error helpers over Aravis' C API (private to vigor_camera_gige).

#include <arv.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vigor/camera_gige/errors.hpp"
#include "vigor/camera_gige/gige_camera.hpp"

namespace vigor::camera_gige::detail {

struct GObjectUnref {
  void operator()(void* object) const {
    if (object != nullptr) g_object_unref(object);
  }
};
template <class T>
using GObjectPtr = std::unique_ptr<T, GObjectUnref>;

// Collects a GError from one call; the destructor frees it.
class GErrorSlot {
 public:
  GErrorSlot() = default;
  GErrorSlot(const GErrorSlot&) = delete;
  GErrorSlot& operator=(const GErrorSlot&) = delete;
  ~GErrorSlot() { clear(); }

  GError** out() {
    clear();
    return &error_;
  }
  bool failed() const { return error_ != nullptr; }
  std::string message() const { return error_ != nullptr ? error_->message : ""; }
  void clear() {
    if (error_ != nullptr) g_error_free(error_);
    error_ = nullptr;
  }
  // Throws FeatureError(feature, value, message) if the last call failed.
  void throw_if_failed(const std::string& feature, const std::string& value) const {
    if (failed()) throw FeatureError(feature, value, message());
  }

 private:
  GError* error_ = nullptr;
};

// The name to hand to arv_camera_new for `device` (IP address, serial number or device id).
// Throws DeviceError naming `device` and the cameras that were found.
std::string resolve_device(const std::string& device);

std::vector<DeviceInfo> discover();

// Sets one feature from its string form, with checks that name the feature and the value.
void set_feature(ArvDevice* device, const std::string& name, const std::string& value);

// "A=1 B=2" -> {{"A","1"},{"B","2"}}; throws FeatureError on an item without '='.
std::vector<std::pair<std::string, std::string>> parse_feature_assignments(const std::string& text);

std::vector<FeatureInfo> list_features(ArvDevice* device);

}  // namespace vigor::camera_gige::detail
