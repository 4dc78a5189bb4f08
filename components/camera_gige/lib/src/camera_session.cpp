#include "camera_session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>

#include "vigor/camera_gige/pixel_format.hpp"

namespace vigor::camera_gige::detail {

namespace {

// GigE Vision bootstrap register "Control Channel Privilege" (GigE Vision 2.0, table 28-1):
// bit 0 exclusive, bit 1 control access.
constexpr guint64 kControlChannelPrivilegeRegister = 0x0a00;

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string number(double value) {
  std::string s = std::to_string(value);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string socket_address_text(GSocketAddress* address) {
  if (address == nullptr || !G_IS_INET_SOCKET_ADDRESS(address)) return "";
  GInetAddress* inet = g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(address));
  gchar* text = g_inet_address_to_string(inet);
  std::string out = text != nullptr ? text : "";
  g_free(text);
  return out;
}

void set_integer(ArvCamera* camera, const char* feature, gint64 value) {
  GErrorSlot error;
  arv_camera_set_integer(camera, feature, value, error.out());
  error.throw_if_failed(feature, std::to_string(value));
}

bool available(ArvCamera* camera, const char* feature) {
  GErrorSlot error;
  return arv_camera_is_feature_available(camera, feature, error.out()) && !error.failed();
}

}  // namespace

CameraSession::CameraSession(const CameraConfig& config) {
  const std::string name = resolve_device(config.device);
  const std::string shown = config.device.empty() ? name : config.device;
  GErrorSlot error;
  camera_.reset(arv_camera_new(name.c_str(), error.out()));
  if (!camera_) {
    throw DeviceError("cannot open camera '" + shown + "'" +
                      (name != shown ? " (Aravis id '" + name + "')" : "") + ": " +
                      (error.failed() ? error.message() : "no answer"));
  }
  g_signal_connect(device(), "control-lost", G_CALLBACK(&CameraSession::on_control_lost), this);

  ArvCamera* cam = camera_.get();
  const auto text = [&](const char* value) { return std::string(value != nullptr ? value : ""); };
  info_.vendor = text(arv_camera_get_vendor_name(cam, error.out()));
  info_.model = text(arv_camera_get_model_name(cam, error.out()));
  info_.serial = text(arv_camera_get_device_serial_number(cam, error.out()));
  info_.id = text(arv_camera_get_device_id(cam, error.out()));
  if (ARV_IS_GV_DEVICE(device())) {
    GSocketAddress* address = arv_gv_device_get_device_address(ARV_GV_DEVICE(device()));
    info_.address = socket_address_text(address);
  }
  error.clear();

  // Out-of-range values must fail here, naming the feature, rather than be clamped silently.
  arv_camera_set_range_check_policy(cam, ARV_RANGE_CHECK_POLICY_ENABLE);
  // A camera left streaming by a previous owner refuses some settings.
  arv_camera_stop_acquisition(cam, error.out());
  error.clear();

  configure(config);
  configure_transport(config);
  payload_ = arv_camera_get_payload(cam, error.out());
  error.throw_if_failed("PayloadSize", "");
  if (payload_ == 0) throw FeatureError("PayloadSize", "0", "the camera reports no payload");
  create_stream(config);
}

CameraSession::~CameraSession() {
  GErrorSlot error;
  if (acquiring_) arv_camera_stop_acquisition(camera_.get(), error.out());
  if (error.failed())
    spdlog::debug("camera '{}': AcquisitionStop failed: {}", info_.id, error.message());
  if (camera_) g_signal_handlers_disconnect_by_data(device(), this);
  // The stream refers to the device: drop it first.
  stream_.reset();
  camera_.reset();
}

void CameraSession::configure(const CameraConfig& config) {
  ArvCamera* cam = camera_.get();
  GErrorSlot error;

  arv_camera_set_acquisition_mode(cam, ARV_ACQUISITION_MODE_CONTINUOUS, error.out());
  error.throw_if_failed("AcquisitionMode", "Continuous");

  if (!config.pixel_format.empty()) {
    if (!find_pixel_format(config.pixel_format)) {
      throw FeatureError(
          "PixelFormat", config.pixel_format,
          "camera_gige cannot publish it; supported: " + supported_pixel_format_names());
    }
    arv_camera_set_pixel_format_from_string(cam, config.pixel_format.c_str(), error.out());
    error.throw_if_failed("PixelFormat", config.pixel_format);
  }

  if (config.binning_x > 0) set_integer(cam, "BinningHorizontal", config.binning_x);
  if (config.binning_y > 0) set_integer(cam, "BinningVertical", config.binning_y);

  if (config.offset_x != 0 || config.offset_y != 0 || config.width != 0 || config.height != 0) {
    // Offsets first to 0 so that the full width and height are allowed, then the region.
    const bool has_offsets = available(cam, "OffsetX") && available(cam, "OffsetY");
    if (has_offsets) {
      set_integer(cam, "OffsetX", 0);
      set_integer(cam, "OffsetY", 0);
    } else if (config.offset_x != 0 || config.offset_y != 0) {
      throw FeatureError("OffsetX", std::to_string(config.offset_x),
                         "the camera has no region offset");
    }
    gint min = 0, max_width = 0, max_height = 0;
    arv_camera_get_width_bounds(cam, &min, &max_width, error.out());
    error.throw_if_failed("Width", "");
    arv_camera_get_height_bounds(cam, &min, &max_height, error.out());
    error.throw_if_failed("Height", "");
    const int width = config.width > 0 ? config.width : max_width - config.offset_x;
    const int height = config.height > 0 ? config.height : max_height - config.offset_y;
    set_integer(cam, "Width", width);
    set_integer(cam, "Height", height);
    if (has_offsets) {
      set_integer(cam, "OffsetX", config.offset_x);
      set_integer(cam, "OffsetY", config.offset_y);
    }
  }

  if (config.exposure_us > 0.0) {
    if (!arv_camera_is_exposure_time_available(cam, error.out())) {
      throw FeatureError("ExposureTime", number(config.exposure_us),
                         "the camera has no exposure time feature");
    }
    arv_camera_set_exposure_time(cam, config.exposure_us, error.out());
    error.throw_if_failed("ExposureTime", number(config.exposure_us) + " us");
  }
  if (config.gain >= 0.0) {
    if (!arv_camera_is_gain_available(cam, error.out())) {
      throw FeatureError("Gain", number(config.gain), "the camera has no gain feature");
    }
    arv_camera_set_gain(cam, config.gain, error.out());
    error.throw_if_failed("Gain", number(config.gain));
  }
  // Aravis turns FrameStart triggering off when it sets a frame rate: triggers come after.
  if (config.frame_rate_hz > 0.0) {
    if (!arv_camera_is_frame_rate_available(cam, error.out())) {
      throw FeatureError("AcquisitionFrameRate", number(config.frame_rate_hz),
                         "the camera has no frame rate feature");
    }
    arv_camera_set_frame_rate(cam, config.frame_rate_hz, error.out());
    error.throw_if_failed("AcquisitionFrameRate", number(config.frame_rate_hz) + " Hz");
  }

  const std::string trigger = lower(config.trigger);
  if (trigger == "off" || trigger.empty()) {
    free_running_ = true;
    if (available(cam, "TriggerMode")) {
      arv_camera_clear_triggers(cam, error.out());
      error.throw_if_failed("TriggerMode", "Off");
    }
  } else {
    free_running_ = false;
    const std::string source = trigger == "software" ? "Software" : config.trigger;
    arv_camera_set_trigger(cam, source.c_str(), error.out());
    error.throw_if_failed("TriggerSource", source);
  }

  for (const auto& [name, value] : parse_feature_assignments(config.features)) {
    set_feature(device(), name, value);
  }
}

void CameraSession::configure_transport(const CameraConfig& config) {
  ArvCamera* cam = camera_.get();
  if (!arv_camera_is_gv_device(cam)) return;
  GErrorSlot error;
  if (config.packet_size > 0) {
    arv_camera_gv_set_packet_size(cam, config.packet_size, error.out());
    error.throw_if_failed("GevSCPSPacketSize", std::to_string(config.packet_size));
  } else {
    arv_camera_gv_auto_packet_size(cam, error.out());
    if (error.failed()) {
      spdlog::warn("camera '{}': packet size negotiation failed ({}); keeping the camera's",
                   info_.id, error.message());
    }
  }
  packet_size_ = static_cast<int>(arv_camera_gv_get_packet_size(cam, error.out()));
  error.throw_if_failed("GevSCPSPacketSize", "");
  if (config.packet_delay_ns > 0) {
    arv_camera_gv_set_packet_delay(cam, config.packet_delay_ns, error.out());
    error.throw_if_failed("GevSCPD", std::to_string(config.packet_delay_ns) + " ns");
  }
}

void CameraSession::create_stream(const CameraConfig& config) {
  GErrorSlot error;
  stream_.reset(arv_camera_create_stream(camera_.get(), nullptr, nullptr, error.out()));
  if (!stream_) {
    throw DeviceError("cannot create the stream of camera '" + info_.id + "': " + error.message());
  }
  if (ARV_IS_GV_STREAM(stream_.get())) {
    if (config.socket_buffer_bytes > 0) {
      g_object_set(stream_.get(), "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED,
                   "socket-buffer-size", config.socket_buffer_bytes, nullptr);
    } else {
      g_object_set(stream_.get(), "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO,
                   "socket-buffer-size", 0, nullptr);
    }
    g_object_set(stream_.get(), "packet-resend",
                 config.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS
                                      : ARV_GV_STREAM_PACKET_RESEND_NEVER,
                 nullptr);
  }
  for (int i = 0; i < config.buffer_count; ++i) push(arv_buffer_new_allocate(payload_));
}

void CameraSession::start_acquisition() {
  GErrorSlot error;
  arv_camera_start_acquisition(camera_.get(), error.out());
  error.throw_if_failed("AcquisitionStart", "");
  acquiring_ = true;
}

bool CameraSession::answers() {
  GErrorSlot error;
  if (ARV_IS_GV_DEVICE(device())) {
    guint32 privilege = 0;
    const bool read = arv_device_read_register(device(), kControlChannelPrivilegeRegister,
                                               &privilege, error.out());
    // A camera that restarted answers but no longer counts us as its controller.
    return read && !error.failed() && (privilege & 0x3u) != 0;
  }
  arv_camera_get_payload(camera_.get(), error.out());
  return !error.failed();
}

void CameraSession::software_trigger() {
  GErrorSlot error;
  arv_camera_software_trigger(camera_.get(), error.out());
  error.throw_if_failed("TriggerSoftware", "");
}

StreamCounters CameraSession::counters() const {
  StreamCounters c;
  guint64 completed = 0, failed = 0, underruns = 0;
  arv_stream_get_statistics(stream_.get(), &completed, &failed, &underruns);
  c.completed = completed;
  c.failed = failed;
  c.underruns = underruns;
  if (ARV_IS_GV_STREAM(stream_.get())) {
    guint64 resent = 0, missing = 0;
    arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_.get()), &resent, &missing);
    c.resent_packets = resent;
    c.missing_packets = missing;
  }
  return c;
}

void CameraSession::on_control_lost(ArvDevice* /*device*/, gpointer self) {
  static_cast<CameraSession*>(self)->control_lost_.store(true);
}

}  // namespace vigor::camera_gige::detail
