#include "visp_data.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vigor/geometry/se3.hpp>

namespace vigor::experiments {
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number in <tag>...</tag> (the first one), nullopt when the tag is absent.
std::optional<double> xml_number(const std::string& text, const std::string& tag,
                                 const std::string& path) {
  const std::regex pattern("<" + tag + ">\\s*([^<]*?)\\s*</" + tag + ">");
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) return std::nullopt;
  try {
    return std::stod(m[1].str());
  } catch (const std::exception&) {
    throw std::runtime_error(path + ": <" + tag + ">: not a number: '" + m[1].str() + "'");
  }
}

std::vector<std::string> images_in(const fs::path& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".pgm" || ext == ".png" || ext == ".ppm") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(folder.string() + ": no images");
  return files;
}

}  // namespace

std::optional<std::string> visp_data_root() {
  const char* env = std::getenv("VIGOR_VISP_DATA");
  const std::string root = env && *env ? env : "/usr/share/visp-images-data/ViSP-images";
  if (!fs::is_directory(fs::path(root) / "mbt")) return std::nullopt;
  return root;
}

std::string visp_data_missing() {
  return "ViSP's reference data not found: install it (apt-get install visp-images-data, about "
         "225 MB; VIGOR_WITH_VISP=1 deploy/install-deps.sh installs it with ViSP) or point "
         "$VIGOR_VISP_DATA at a ViSP-images folder";
}

Eigen::Isometry3d read_visp_pose(const std::string& path) {
  std::istringstream in(read_text(path));
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (v.size() == 6) {
    pose = geometry::from_translation_rotvec({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
  } else if (v.size() == 16) {
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = v[i];
    pose.matrix() = m;
  } else {
    throw std::runtime_error(path + ": expected 6 numbers (t, theta-u) or 16 (4x4), got " +
                             std::to_string(v.size()));
  }
  if (!geometry::is_finite(pose)) throw std::runtime_error(path + ": not a finite rigid pose");
  return pose;
}

void read_visp_xml(const std::string& path, geometry::CameraIntrinsics& camera,
                   VispEdgeSettings& settings) {
  const std::string text = read_text(path);
  auto required = [&](const std::string& tag) {
    const auto v = xml_number(text, tag, path);
    if (!v) throw std::runtime_error(path + ": <" + tag + "> missing");
    return *v;
  };
  camera.fx = required("px");
  camera.fy = required("py");
  camera.cx = required("u0");
  camera.cy = required("v0");
  auto optional = [&](const std::string& tag, double& target) {
    if (const auto v = xml_number(text, tag, path)) target = *v;
  };
  double size = settings.mask_size, number = settings.mask_number, range = settings.range;
  optional("size", size);
  optional("nb_mask", number);
  optional("tracking", range);
  settings.mask_size = static_cast<unsigned>(size);
  settings.mask_number = static_cast<unsigned>(number);
  settings.range = static_cast<unsigned>(range);
  optional("edge_threshold", settings.threshold);
  optional("mu1", settings.mu1);
  optional("mu2", settings.mu2);
  optional("step", settings.sample_step);
  optional("angle_appear", settings.angle_appear_deg);
  optional("angle_disappear", settings.angle_disappear_deg);
  optional("near_clipping", settings.near_clipping_m);
  optional("far_clipping", settings.far_clipping_m);
}

std::vector<VispSequence> visp_sequences(const std::string& root, bool real) {
  const fs::path r(root);
  std::vector<VispSequence> out;
  if (real) {
    // ViSP's mbtEdgeTracking example: the cube video, started from cube.0.pos.
    for (const std::string model : {"cube", "cube_and_cylinder"}) {
      VispSequence s;
      s.name = model == "cube" ? "cube" : "cube+cylinder";
      s.real = true;
      s.frames = images_in(r / "mbt" / "cube");
      s.model = (r / "mbt" / (model + ".cao")).string();
      read_visp_xml((r / "mbt" / "cube.xml").string(), s.camera, s.visp_settings);
      s.start = read_visp_pose((r / "mbt" / "cube.0.pos").string());
      out.push_back(std::move(s));
    }
  } else {
    // ViSP's testGenericTrackerDepth data: the castle rendered along a known camera path.
    const fs::path castle = r / "mbt-depth" / "Castle-simu";
    VispSequence s;
    s.name = "castle";
    s.frames = images_in(castle / "Images");
    s.model = (castle / "Models" / "chateau.cao").string();
    read_visp_xml((castle / "Config" / "chateau.xml").string(), s.camera, s.visp_settings);
    for (size_t i = 0; i < s.frames.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "Camera_%03zu.txt", i + 1);
      s.truth.push_back(read_visp_pose((castle / "CameraPose" / name).string()));
    }
    s.start = s.truth.front();
    out.push_back(std::move(s));
  }
  for (VispSequence& s : out) {
    const cv::Mat first = cv::imread(s.frames.front(), cv::IMREAD_GRAYSCALE);
    if (first.empty()) throw std::runtime_error(s.frames.front() + ": not a readable image");
    s.camera.width = first.cols;
    s.camera.height = first.rows;
  }
  return out;
}

}  // namespace vigor::experiments
