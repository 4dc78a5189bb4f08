#include "aravis_support.hpp"

#include <arpa/inet.h>

#include <sstream>

namespace vigor::camera_gige::detail {

namespace {

bool is_ipv4_address(const std::string& text) {
  in_addr address{};
  return inet_pton(AF_INET, text.c_str(), &address) == 1;
}

std::string text_or_empty(const char* text) { return text != nullptr ? text : ""; }

std::string describe(const std::vector<DeviceInfo>& devices) {
  if (devices.empty()) return "no GigE Vision camera was discovered";
  std::string out = "discovered:";
  for (const auto& d : devices) {
    out += " '" + d.id + "' (serial " + d.serial + ", address " + d.address + ")";
  }
  return out;
}

const char* access_name(ArvGcAccessMode mode) {
  switch (mode) {
    case ARV_GC_ACCESS_MODE_RO:
      return "RO";
    case ARV_GC_ACCESS_MODE_WO:
      return "WO";
    case ARV_GC_ACCESS_MODE_RW:
      return "RW";
    default:
      return "--";
  }
}

void walk(ArvGc* genicam, const char* name, int depth, std::vector<FeatureInfo>& out) {
  ArvGcNode* node = arv_gc_get_node(genicam, name);
  if (node == nullptr || !ARV_IS_GC_FEATURE_NODE(node)) return;
  auto* feature = ARV_GC_FEATURE_NODE(node);

  FeatureInfo info;
  info.name = name;
  info.depth = depth;
  info.type = G_OBJECT_TYPE_NAME(node);
  if (info.type.rfind("ArvGc", 0) == 0) info.type.erase(0, 5);

  if (ARV_IS_GC_CATEGORY(node)) {
    out.push_back(info);
    for (const GSList* child = arv_gc_category_get_features(ARV_GC_CATEGORY(node));
         child != nullptr; child = child->next) {
      walk(genicam, static_cast<const char*>(child->data), depth + 1, out);
    }
    return;
  }

  GErrorSlot error;
  const bool implemented = arv_gc_feature_node_is_implemented(feature, error.out());
  if (!implemented || error.failed()) return;
  info.available = arv_gc_feature_node_is_available(feature, error.out()) && !error.failed();
  const ArvGcAccessMode access = arv_gc_feature_node_get_actual_access_mode(feature);
  info.access = access_name(access);
  if (info.available && access != ARV_GC_ACCESS_MODE_WO && !ARV_IS_GC_COMMAND(node)) {
    const char* value = arv_gc_feature_node_get_value_as_string(feature, error.out());
    // Appended rather than "<" + message: GCC 12 warns falsely (-Wrestrict) on that operator+.
    if (error.failed()) {
      info.value.append("<").append(error.message()).append(">");
    } else {
      info.value = text_or_empty(value);
    }
  }
  out.push_back(std::move(info));
}

}  // namespace

std::vector<DeviceInfo> discover() {
  arv_update_device_list();
  std::vector<DeviceInfo> devices;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    DeviceInfo d;
    d.id = text_or_empty(arv_get_device_id(i));
    d.vendor = text_or_empty(arv_get_device_vendor(i));
    d.model = text_or_empty(arv_get_device_model(i));
    d.serial = text_or_empty(arv_get_device_serial_nbr(i));
    d.address = text_or_empty(arv_get_device_address(i));
    devices.push_back(std::move(d));
  }
  return devices;
}

std::string resolve_device(const std::string& device) {
  // An address needs no discovery: Aravis talks to it directly (works across subnets too).
  if (is_ipv4_address(device)) return device;

  const auto devices = discover();
  if (device.empty()) {
    if (devices.empty()) throw DeviceError("no camera given and " + describe(devices));
    return devices.front().id;
  }
  for (const auto& d : devices) {
    if (d.id == device || d.serial == device || d.address == device) return d.id;
  }
  throw DeviceError("camera '" + device +
                    "' not found: it is neither an IPv4 address nor the serial number or Aravis "
                    "device id of a discovered camera; " +
                    describe(devices));
}

void set_feature(ArvDevice* device, const std::string& name, const std::string& value) {
  ArvGcNode* node = arv_device_get_feature(device, name.c_str());
  if (node == nullptr || !ARV_IS_GC_FEATURE_NODE(node)) {
    throw FeatureError(name, value, "the camera has no such feature");
  }
  auto* feature = ARV_GC_FEATURE_NODE(node);
  GErrorSlot error;
  if (ARV_IS_GC_COMMAND(node)) {
    arv_gc_command_execute(ARV_GC_COMMAND(node), error.out());
  } else {
    arv_gc_feature_node_set_value_from_string(feature, value.c_str(), error.out());
  }
  error.throw_if_failed(name, value);
}

std::vector<std::pair<std::string, std::string>> parse_feature_assignments(
    const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw FeatureError(item, "", "expected Name=Value in the features list '" + text + "'");
    }
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

std::vector<FeatureInfo> list_features(ArvDevice* device) {
  std::vector<FeatureInfo> out;
  ArvGc* genicam = arv_device_get_genicam(device);
  if (genicam != nullptr) walk(genicam, "Root", 0, out);
  return out;
}

}  // namespace vigor::camera_gige::detail
