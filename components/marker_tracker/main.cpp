// marker_tracker: the effector's control patches in each camera of the fixed stereo rig (paper
// §3). Every frame of camera/<name>/frame goes through that camera's PatchTracker (models from
// the rig calibration, the patch layout from its file) and out as markers/<name>/points, with the
// image's stamp and sequence number, one point per patch, each flagged valid or not.
#include <spdlog/spdlog.h>

#include <mutex>

#include "vigor/marker_tracker/patch_tracker.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/stereo/rig_calibration.hpp"

namespace vigor::marker_tracker {
namespace {

struct MarkerTrackerConfig {
  std::string calibration_file, patches_file;
  std::string camera_names;
  PatchTrackerOptions tracker;
  int min_tracked = 0;

  void declare(runtime::Parameters& p) {
    p.declare("calibration_file", calibration_file, "",
              "rig calibration (vigor calibrate-rig): each camera's intrinsics and pose");
    p.declare("patches_file", patches_file, "", "the effector's control patches (layout file)");
    p.declare("cameras", camera_names, "left,right",
              "cameras to track, comma-separated (camera/<name>/frame in, markers/<name>/points "
              "out; each must be in the calibration)");
    p.declare("blobs.threshold", tracker.blobs.threshold, 170.0,
              "grey level above which a pixel belongs to a bright blob", {1.0, 254.0});
    p.declare("blobs.min_area", tracker.blobs.min_area, 8.0, "smallest blob, px", {1.0, 1e6});
    p.declare("blobs.max_area", tracker.blobs.max_area, 4000.0, "largest blob, px", {1.0, 1e7});
    p.declare("blobs.max_elongation", tracker.blobs.max_elongation, 2.5,
              "ratio of a blob's principal axes above which it is no patch", {1.0, 100.0});
    p.declare("search_radius_px", tracker.search_radius_px, 20.0,
              "window half-size around each patch's prediction while tracking", {2.0, 1000.0});
    p.declare("max_rms_px", tracker.max_rms_px, 1.0,
              "the patches must fit one pose of the layout within this rms", {0.01, 100.0});
    p.declare("identify.max_rms_px", tracker.identify.max_rms_px, 1.0,
              "a whole-image identification must fit the layout within this rms", {0.01, 100.0});
    p.declare("min_tracked", min_tracked, 3,
              "fewer patches found than this: search the whole image", {3, 64});
  }
};


class MarkerTracker {
 public:
  MarkerTracker(runtime::Context& ctx, const MarkerTrackerConfig& config) : ctx_(ctx) {
    if (config.calibration_file.empty()) throw runtime::ConfigError("calibration_file: required");
    if (config.patches_file.empty()) throw runtime::ConfigError("patches_file: required");
    const stereo::RigCalibration rig = stereo::load_rig_calibration(config.calibration_file);
    const stereo::PatchLayout layout = stereo::load_patch_layout(config.patches_file);
    PatchTrackerOptions options = config.tracker;
    options.min_tracked = static_cast<std::size_t>(config.min_tracked);
    const auto names = stereo::camera_names(config.camera_names);
    if (names.empty()) throw runtime::ConfigError("cameras: no camera named");
    for (const auto& name : names) {
      const stereo::CameraCalibration* c = rig.find(name);
      if (!c) {
        throw runtime::ConfigError("cameras: '" + name + "' is not in " + config.calibration_file);
      }
      auto cam = std::make_unique<Camera>();
      cam->name = name;
      cam->tracker = std::make_unique<PatchTracker>(layout, geometry::CameraModel(c->intrinsics),
                                                    options);
      cam->points_pub = std::make_unique<runtime::Publisher<msg::ImagePoints>>(
          ctx.participant(), "markers/" + name + "/points", runtime::QosKind::kState);
      Camera* raw = cam.get();
      cam->frame_sub = std::make_unique<runtime::Subscriber<msg::ImageFrame>>(
          ctx.participant(), "camera/" + name + "/frame", runtime::QosKind::kImageFrame,
          [this, raw](const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
            on_frame(*raw, m, meta);
          });
      cameras_.push_back(std::move(cam));
    }
    ctx.health().set(msg::HEALTH_WARNING, "waiting for frames");
    ctx.every(std::chrono::seconds(1), [this] { report(); });
    spdlog::info("marker_tracker: {} patches, cameras {}", layout.size(), config.camera_names);
  }

 private:
  struct Camera {
    std::string name;
    std::mutex mutex;
    std::unique_ptr<PatchTracker> tracker;
    std::unique_ptr<runtime::Publisher<msg::ImagePoints>> points_pub;
    cv::Mat frame, gray;
    uint64_t seq = 0, frames = 0, searches = 0;
    double ms_sum = 0;
    std::size_t visible = 0;
    std::string reason;
    bool tracking = false;
    // Last: destroyed first, so that no callback runs into the members above.
    std::unique_ptr<runtime::Subscriber<msg::ImageFrame>> frame_sub;
  };

  void on_frame(Camera& cam, const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
    std::lock_guard lock(cam.mutex);
    const int64_t t0 = runtime::monotonic_ns();
    msg::ImagePoints out;
    out.header().stamp_ns(m.stamp_ns());
    out.header().frame_id(cam.name);
    out.header().seq(++cam.seq);
    out.camera_id(cam.name);
    out.image_seq(m.seq());
    PatchObservation o;
    try {
      // Copied out of the loan first, and the loan checked right after: a search of the whole
      // image can take longer than a frame period, and the camera reuses its slots.
      msg_convert::view_of(m).copyTo(cam.frame);
      if (!meta.still_valid()) throw std::invalid_argument("frame overwritten while copying it");
      cv::Mat image = cam.frame;
      image = msg_convert::mono8_of(image, cam.gray);
      o = cam.tracker->update(image, m.stamp_ns());
    } catch (const std::invalid_argument& e) {
      o = {};
      o.reason = std::string("bad image: ") + e.what();
    }
    for (std::size_t i = 0; i < cam.tracker->layout().size(); ++i) {
      msg::ImagePoint p;
      p.id(stereo::PatchLayout::id_of(i));
      if (i < o.points.size() && o.points[i].valid) {
        p.u(o.points[i].pixel.x());
        p.v(o.points[i].pixel.y());
        p.valid(true);
      } else {
        p.valid(false);
      }
      out.points().push_back(p);
    }
    cam.points_pub->publish(out);
    ++cam.frames;
    cam.searches += o.searched_whole_image ? 1 : 0;
    cam.ms_sum += (runtime::monotonic_ns() - t0) * 1e-6;
    // Logged when the state or the number of patches changes, not on every new figure.
    const bool tracking = o.state == PatchTrackState::kTracking;
    if (tracking != cam.tracking || o.visible != cam.visible) {
      if (tracking && o.visible == cam.tracker->layout().size()) {
        spdlog::info("{}: tracking all {} patches", cam.name, o.visible);
      } else {
        spdlog::warn("{}: {}", cam.name, o.reason.empty() ? "searching" : o.reason);
      }
    }
    cam.visible = o.visible;
    cam.reason = o.reason;
    cam.tracking = tracking;
  }

  void report() {
    auto& h = ctx_.health();
    bool all_tracking = true, any_frames = false;
    std::string problem;
    for (auto& c : cameras_) {
      std::lock_guard lock(c->mutex);
      h.set_stat(c->name + ".visible", static_cast<double>(c->visible));
      h.set_stat(c->name + ".frames", static_cast<double>(c->frames));
      h.set_stat(c->name + ".searches", static_cast<double>(c->searches));
      h.set_stat(c->name + ".ms_per_frame", c->frames ? c->ms_sum / double(c->frames) : 0.0);
      any_frames |= c->frames > 0;
      if (!c->tracking) {
        all_tracking = false;
        problem += (problem.empty() ? "" : "; ") + c->name + ": " + c->reason;
      }
    }
    if (!any_frames) {
      h.set(msg::HEALTH_WARNING, "waiting for frames");
    } else if (!all_tracking) {
      h.set(msg::HEALTH_WARNING, problem);
    } else {
      h.set(msg::HEALTH_OK, "tracking");
    }
  }

  runtime::Context& ctx_;
  std::vector<std::unique_ptr<Camera>> cameras_;
};

}  // namespace
}  // namespace vigor::marker_tracker

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::marker_tracker::MarkerTracker,
                                        vigor::marker_tracker::MarkerTrackerConfig>(
      argc, argv, "marker_tracker",
      "Control-patch tracker of the fixed stereo rig (paper §3): camera/<name>/frame in, "
      "markers/<name>/points (ImagePoints: id, sub-pixel centre, valid) out, per camera.");
}
