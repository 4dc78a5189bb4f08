# `vigor plot` (run as vigor_plot): PNG figures from an MCAP recording. Three layers: a small
# plotting module over OpenCV drawing (no DDS, no recording), the recording's decoding and the
# figures (paper Figs. 7 and 8, tracker, latency), and a thin CLI.
vigor_add_library(vigor_plot_tool_chart
  SOURCES lib/src/ticks.cpp lib/src/chart.cpp lib/src/figure.cpp
  PUBLIC_DEPS ${OpenCV_LIBS})
vigor_add_library(vigor_plot_tool
  SOURCES lib/src/recording.cpp lib/src/plot_common.cpp lib/src/convergence_plot.cpp
          lib/src/image_points_plot.cpp lib/src/tracker_plot.cpp lib/src/latency_plot.cpp
          lib/src/plot_cli.cpp
  PUBLIC_DEPS vigor_plot_tool_chart Eigen3::Eigen
  DEPS vigor_mcap vigor_msgs vigor_msg_convert vigor_pose_servo vigor_kinematics CLI11::CLI11
       spdlog::spdlog)
vigor_add_executable(vigor_plot SOURCES main.cpp DEPS vigor_plot_tool spdlog::spdlog)
