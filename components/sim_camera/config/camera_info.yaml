# The simulated eye-in-hand camera: the nominal camera sim_camera uses when camera_info_file is
# empty (640 x 480, f = 800 px, no distortion), written out as a ROS camera_info file.
image_width: 640
image_height: 480
camera_name: sim_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [800, 0, 319.5, 0, 800, 239.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [800, 0, 319.5, 0, 0, 800, 239.5, 0, 0, 0, 1, 0]
