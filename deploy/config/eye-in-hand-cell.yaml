# The simulated eye-in-hand cell as it truly is (common/cell): where the camera sits on the
# flange, whether a turntable carries the part, where the part is. robot_sim, sim_camera and
# gige_sim all read this one file (--config), so that the controller, the renderer and the
# experiments simulate the same world. These are the defaults (`robot_sim --print-config` lists
# them with their ranges). What the gateway and the servo believe (their calibrations) is set in
# the launch file, not here: a wrong calibration is a fault to be tested, not a different world.
# The robot base frame is the world frame.
cell:
  camera_from_flange:            # the eye-in-hand mount
    translation: [0, 0.08, -0.05]     # m
    rotation: [0, 0, 0]               # rotation vector, rad
  turntable:
    present: false                    # true: the part rides on a turntable (controller axis 7)
    angle: 0                          # rad, at start
    speed: 0                          # rad/s towards a requested angle; 0: steps at once
    base_from_turntable:              # its z axis is the rotation axis, origin on the table top
      translation: [0.55, 0, 0]       # m
      rotation: [0, 0, 0]             # rad
  turntable_from_part:                # the part on the table: under the camera at the ready pose
    translation: [-0.041624, -0.08, 0.01]
    rotation: [0, 0, 0]
