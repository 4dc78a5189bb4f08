#pragma once
// One CSV row per tracked frame: frame,status,rx,ry,rz,tx,ty,tz,residual_px,inliers,reason
// (rotation vector in radians and translation in metres of camera_from_object).

#include <Eigen/Geometry>
#include <ostream>
#include <string>

namespace vigor::track_tool {

struct PoseRow {
  std::string frame;
  std::string status;
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  double residual_px = 0;
  int inliers = 0;
  std::string reason;
};

void write_csv_header(std::ostream& out);
void write_csv_row(std::ostream& out, const PoseRow& row);

}  // namespace vigor::track_tool
