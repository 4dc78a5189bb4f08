#include "vigor/track_tool/pose_csv.hpp"

#include <cstdio>

#include <vigor/geometry/se3.hpp>

namespace vigor::track_tool {
namespace {

// RFC 4180 quoting, only when needed (reasons may contain commas).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c == '\n' ? ' ' : c;
  }
  return quoted + "\"";
}

}  // namespace

void write_csv_header(std::ostream& out) {
  out << "frame,status,rx,ry,rz,tx,ty,tz,residual_px,inliers,reason\n";
}

void write_csv_row(std::ostream& out, const PoseRow& row) {
  const Eigen::Vector3d w = geometry::so3_log(row.camera_from_object.linear());
  const Eigen::Vector3d t = row.camera_from_object.translation();
  char numbers[256];
  // 1e-9 rad and m: the tracker's sub-micrometre jitter stays visible.
  std::snprintf(numbers, sizeof numbers, "%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.4f,%d", w.x(), w.y(),
                w.z(), t.x(), t.y(), t.z(), row.residual_px, row.inliers);
  out << csv_field(row.frame) << ',' << row.status << ',' << numbers << ','
      << csv_field(row.reason) << '\n';
}

}  // namespace vigor::track_tool
