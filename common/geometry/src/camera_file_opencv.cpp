// cv::FileStorage camera files (YAML "%YAML:1.0", XML, JSON) as OpenCV's calibration samples,
// opencv_interactive-calibration and `fs << "camera_matrix" << K` write them.
#include <opencv2/core.hpp>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_file.hpp"

namespace vigor::geometry::detail {

namespace {

// The key names in use: OpenCV's samples first, then interactive-calibration's and the short ones.
constexpr const char* kCameraMatrixKeys[] = {"camera_matrix", "cameraMatrix", "K"};
constexpr const char* kDistortionKeys[] = {"distortion_coefficients", "distCoeffs", "dist_coeffs",
                                           "D"};

class Reader {
 public:
  Reader(std::string path, const cv::FileNode& root) : path_(std::move(path)), root_(root) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw std::runtime_error(path_ + ": " + key + ": " + message);
  }

  // The one of `keys` the file has; "" if none; an error if it has two (which one is meant?).
  template <size_t N>
  std::string key_of(const char* const (&keys)[N]) const {
    std::string found;
    for (const char* key : keys) {
      if (root_[key].empty()) continue;
      if (!found.empty()) fail(found, std::string("and ") + key + " both given; keep one");
      found = key;
    }
    return found;
  }

  std::optional<int> optional_int(const std::string& key) const {
    const cv::FileNode n = root_[key];
    if (n.empty()) return std::nullopt;
    if (!n.isInt()) fail(key, "expected an integer, got " + got(n));
    return static_cast<int>(n);
  }

  int positive_int(const cv::FileNode& n, const std::string& key) const {
    if (!n.isInt() || static_cast<int>(n) <= 0) {
      fail(key, "expected a positive integer, got " + got(n));
    }
    return static_cast<int>(n);
  }

  // An !!opencv-matrix {rows, cols, dt, data}, row-major; its shape through rows and cols.
  std::vector<double> matrix(const std::string& key, int& rows, int& cols) const {
    const cv::FileNode m = root_[key];
    if (!m.isMap() || m["rows"].empty() || m["cols"].empty() || m["data"].empty()) {
      fail(key, "expected an opencv-matrix (rows, cols, dt, data), got " + got(m));
    }
    rows = m["rows"].isInt() ? static_cast<int>(m["rows"]) : -1;
    cols = m["cols"].isInt() ? static_cast<int>(m["cols"]) : -1;
    if (rows < 0 || cols < 0) fail(key, "expected integer rows and cols");
    const cv::FileNode data = m["data"];
    const size_t expected = static_cast<size_t>(rows) * static_cast<size_t>(cols);
    if (!data.isSeq() || data.size() != expected) {
      fail(key, "expected data of " + std::to_string(expected) + " numbers (" +
                    std::to_string(rows) + "x" + std::to_string(cols) + "), got " + got(data));
    }
    std::vector<double> values;
    for (size_t i = 0; i < data.size(); ++i) {
      const cv::FileNode e = data[static_cast<int>(i)];
      if (!e.isReal() && !e.isInt()) {
        fail(key, "data[" + std::to_string(i) + "]: expected a number, got " + got(e));
      }
      values.push_back(static_cast<double>(e));
    }
    return values;
  }

  const cv::FileNode& root() const { return root_; }

  static std::string quoted(const std::string& s) {
    std::string q = "'";  // not "'" + s: GCC 12 warns wrongly (-Wrestrict) on that temporary
    q += s;
    q += "'";
    return q;
  }

  static std::string got(const cv::FileNode& n) {
    if (n.empty()) return "nothing";
    if (n.isInt() || n.isReal()) return std::to_string(static_cast<double>(n));
    if (n.isString()) return quoted(static_cast<std::string>(n));
    if (n.isSeq()) return "a list of " + std::to_string(n.size());
    if (n.isMap()) return "a map";
    return "nothing";
  }

 private:
  std::string path_;
  cv::FileNode root_;
};

// image_width and image_height (OpenCV's samples) or cameraResolution [w, h]
// (interactive-calibration, a cv::Size).
void read_size(const Reader& reader, CameraIntrinsics& k) {
  const cv::FileNode resolution = reader.root()["cameraResolution"];
  if (!resolution.empty() && reader.root()["image_width"].empty()) {
    if (!resolution.isSeq() || resolution.size() != 2) {
      reader.fail("cameraResolution", "expected [width, height], got " + Reader::got(resolution));
    }
    k.width = reader.positive_int(resolution[0], "cameraResolution[0]");
    k.height = reader.positive_int(resolution[1], "cameraResolution[1]");
    return;
  }
  const auto side = [&](const char* key) {
    const cv::FileNode n = reader.root()[key];
    if (n.empty()) reader.fail(key, "missing key (or cameraResolution)");
    return reader.positive_int(n, key);
  };
  k.width = side("image_width");
  k.height = side("image_height");
}

// The model: named (distortion_model, as in ROS), flagged (fisheye_model: 1, OpenCV's tutorial),
// or told by the number of coefficients. Four alone is refused: cv::calibrateCamera's k1 k2 p1 p2
// and cv::fisheye's k1..k4 cannot be told apart, and guessing wrong bends every ray.
DistortionModel read_model(const Reader& reader, const std::string& key, std::vector<double>& d) {
  const cv::FileNode named = reader.root()["distortion_model"];
  if (!named.empty()) {
    const std::optional<DistortionModel> model =
        named.isString() ? distortion_model_named(static_cast<std::string>(named)) : std::nullopt;
    if (!model) {
      reader.fail("distortion_model", std::string("expected one of ") + kDistortionModelNames +
                                          ", got " + Reader::got(named));
    }
    return *model;
  }
  if (reader.optional_int("fisheye_model").value_or(0) != 0) return DistortionModel::kEquidistant;
  switch (d.size()) {
    case 5:
      return DistortionModel::kPlumbBob;
    case 8:
      return DistortionModel::kRationalPolynomial;
    case 12:
    case 14:
      // Thin prism (s1..s4) and tilt (tauX, tauY) follow k1..k6; usable only when unused.
      for (size_t i = 8; i < d.size(); ++i) {
        if (d[i] != 0.0) {
          reader.fail(key, "thin-prism and tilted-sensor coefficients (entries 8 to " +
                               std::to_string(d.size() - 1) +
                               ") are not supported; only 4 (with fisheye_model or "
                               "distortion_model), 5 or 8 coefficients");
        }
      }
      d.resize(8);
      return DistortionModel::kRationalPolynomial;
    case 4:
      reader.fail(key,
                  "4 coefficients are k1 k2 p1 p2 (cv::calibrateCamera) or k1..k4 (cv::fisheye): "
                  "say which with fisheye_model: 0 or 1, or distortion_model: plumb_bob or "
                  "equidistant");
    default:
      reader.fail(key, "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(d.size()));
  }
}

// "<path>:<line>: not a readable ...: <what the parser says>". OpenCV 4.6 puts "<name>(<line>):
// <message>" in Exception::func and its own function name in err (the arguments of cv::error are
// swapped in FileStorage::Impl::parseError), so both are searched for that form.
[[noreturn]] void fail_to_parse(const std::string& path, const cv::Exception& e, int added_lines) {
  static const std::regex kLineAndMessage(R"(\((\d+)\): (.*)$)");
  std::string where = path, what = e.err;
  for (const std::string& text : {e.func, e.err}) {
    std::smatch m;
    if (std::regex_search(text, m, kLineAndMessage)) {
      where += ":" + std::to_string(std::stoi(m[1]) - added_lines);
      what = m[2];
      break;
    }
  }
  throw std::runtime_error(where + ": not a readable OpenCV FileStorage file: " + what);
}

}  // namespace

CameraIntrinsics load_opencv_camera_file(const std::string& path, const std::string& text) {
  // cv::FileStorage tells its formats by their first bytes ("%YAML", "<?xml", "{"), which a
  // hand-edited YAML may have lost.
  const size_t start = text.find_first_not_of(" \t\r\n");
  const bool signed_ = start != std::string::npos &&
                       (text.compare(start, 5, "%YAML") == 0 ||
                        text.compare(start, 5, "<?xml") == 0 || text.compare(start, 1, "{") == 0);
  const int added_lines = signed_ ? 0 : 1;
  cv::FileStorage fs;
  try {
    fs.open(signed_ ? text : "%YAML:1.0\n" + text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    fail_to_parse(path, e, added_lines);
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": not a readable OpenCV FileStorage file");
  const cv::FileNode root = fs.root();
  if (!root.isMap()) throw std::runtime_error(path + ": expected a map at the top level");
  const Reader reader(path, root);

  CameraIntrinsics k;
  read_size(reader, k);

  const std::string K_key = reader.key_of(kCameraMatrixKeys);
  if (K_key.empty()) reader.fail("camera_matrix", "missing key (or cameraMatrix, K)");
  int rows = 0, cols = 0;
  const std::vector<double> K = reader.matrix(K_key, rows, cols);
  if (rows != 3 || cols != 3) {
    reader.fail(K_key,
                "expected a 3x3 matrix, got " + std::to_string(rows) + "x" + std::to_string(cols));
  }
  const std::string K_problem = camera_matrix_problem(K, k.width, k.height);
  if (!K_problem.empty()) reader.fail(K_key, K_problem);
  k.fx = K[0];
  k.skew = K[1];
  k.cx = K[2];
  k.fy = K[4];
  k.cy = K[5];

  const std::string d_key = reader.key_of(kDistortionKeys);
  if (d_key.empty()) {
    reader.fail("distortion_coefficients", "missing key (or distCoeffs, dist_coeffs, D)");
  }
  std::vector<double> d = reader.matrix(d_key, rows, cols);
  if (rows != 1 && cols != 1) {
    reader.fail(d_key, "expected a row or a column, got " + std::to_string(rows) + "x" +
                           std::to_string(cols));
  }
  // Before the model: a NaN must not pass for an unused thin-prism entry.
  if (const std::string p = non_finite_problem(d); !p.empty()) reader.fail(d_key, p);
  k.distortion_model = read_model(reader, d_key, d);
  const std::string d_problem = distortion_problem(k.distortion_model, d);
  if (!d_problem.empty()) reader.fail(d_key, d_problem);
  if (k.distortion_model != DistortionModel::kNone) k.distortion = d;
  return k;
}

}  // namespace vigor::geometry::detail
