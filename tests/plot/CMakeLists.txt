# vigor plot: the plotting module, and the figures drawn from synthetic recordings.
vigor_add_gtest(test_plot_chart SOURCES test_chart.cpp DEPS vigor_plot_tool_chart LABELS unit)
vigor_add_gtest(test_plot_tool SOURCES test_plot_tool.cpp
  DEPS vigor_plot_tool vigor_mcap vigor_msgs vigor_msg_convert vigor_pose_servo vigor_runtime_process
       vigor_test_support
  LABELS unit TIMEOUT 120)
add_dependencies(test_plot_tool vigor_plot)
