// vigor_calibrate_camera: a folder of chessboard images -> ROS camera_info YAML with the
// intrinsics, distortion and RMS reprojection error; one progress line per image.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <vigor/calibration_tool/chessboard_calibration.hpp>

int main(int argc, char** argv) {
  CLI::App app{
      "vigor_calibrate_camera: calibrate a camera from a folder of chessboard images "
      "and write a ROS camera_info YAML"};
  std::string folder, output = "camera_info.yaml", camera_name = "camera", model = "plumb_bob";
  vigor::calibration_tool::CalibrationOptions options;
  app.add_option("folder", folder, "folder of chessboard images")->required();
  app.add_option("-o,--output", output, "camera_info YAML to write");
  app.add_option("--columns", options.board.inner_columns, "inner corners per board row")
      ->required();
  app.add_option("--rows", options.board.inner_rows, "inner corners per board column")->required();
  app.add_option("--square", options.board.square_size_m, "square size in metres")->required();
  app.add_option("--camera-name", camera_name, "camera_name written into the YAML");
  app.add_option("--model", model, "distortion model")
      ->check(CLI::IsMember({"none", "plumb_bob", "rational_polynomial"}));
  app.add_option("--min-views", options.min_views, "fewest usable views accepted");
  CLI11_PARSE(app, argc, argv);

  using vigor::geometry::DistortionModel;
  options.model = model == "none"                  ? DistortionModel::kNone
                  : model == "rational_polynomial" ? DistortionModel::kRationalPolynomial
                                                   : DistortionModel::kPlumbBob;
  try {
    const auto result = vigor::calibration_tool::calibrate_folder(
        folder, options, [](const vigor::calibration_tool::ViewResult& view, int index, int total) {
          std::printf("[%d/%d] %s: %s\n", index + 1, total, view.name.c_str(),
                      view.found ? "board found" : view.problem.c_str());
          std::fflush(stdout);
        });
    vigor::calibration_tool::save_calibration(output, result, camera_name);
    const auto& k = result.intrinsics;
    std::printf(
        "%d of %zu views used; fx %.3f fy %.3f cx %.3f cy %.3f; RMS reprojection error "
        "%.4f px; wrote %s\n",
        result.used_views, result.views.size(), k.fx, k.fy, k.cx, k.cy, result.rms_px,
        output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
