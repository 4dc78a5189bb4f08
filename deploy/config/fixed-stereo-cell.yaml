# The simulated fixed-stereo cell of paper §3 as it truly is: the part where it lies (cell.*, as
# in the eye-in-hand cell, common/cell) and the stereo rig watching the robot (rig.*). stereo_sim
# reads this file; `stereo_sim --print-config` lists every key with its range. These are the
# defaults. What the servo believes about the rig is its calibration
# (fixed-stereo-rig-calibration.yaml, made by `vigor calibrate-rig`), never this file: move the
# rig here (rig.azimuth_deg, rig.look_at) and the calibration is stale until calibrated again.
cell:
  turntable:
    present: false
    base_from_turntable:          # without a turntable: where the part's support is
      translation: [0.55, 0, 0]
      rotation: [0, 0, 0]
  turntable_from_part:
    translation: [-0.041624, -0.08, 0.01]
    rotation: [0, 0, 0]
rig:
  look_at: [0.5, 0.0, 0.2]        # the fixation point, base frame, m
  distance: 2.0                   # m from the rig's centre (paper §4.1: "seen from 2 m")
  azimuth_deg: 0                  # the rig stands in front of the robot (+x)
  elevation_deg: 25
  baseline: 0.4                   # m between the cameras
  vergence_deg: 11.42             # the optical axes cross at look_at
  image_size: [1024, 768]
  focal_px: 1800
  principal_point: [511.5, 383.5]
  distortion: [0, 0]
  reflections: [0.62, 0.08, 0.012, 0.4, -0.18, 0.012]   # two glints on the table, not patches
  reflection_radius: 0.006
