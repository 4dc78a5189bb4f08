# The simulated fixed-stereo cell of paper §3 as it truly is: the part where it lies (cell.*, as
# in the eye-in-hand cell, common/cell) and the stereo rig watching the robot (rig.*). stereo_sim
# reads this file; `stereo_sim --print-config` lists every key with its range. These are the
# defaults. What the servo believes about the rig is its calibration
# (fixed-stereo-rig-calibration.yaml, made by `vigor calibrate-rig`), never this file: move the
# rig here (rig.azimuth_deg, rig.look_at) and the calibration is stale until calibrated again.
# The part is the double-bottom block (models/hull_block.obj, with the coded targets of
# models/workpiece_targets.yaml): its plate on the table, centred under the effector's patches at
# the RX90's ready pose, x towards the rig, so that its brackets stand to either side of the
# patches and hide none of them from either camera. Moved by a few cm or turned by up to +-10 deg
# (turntable_from_part) every target stays in view of both cameras.
cell:
  turntable:
    present: false
    base_from_turntable:          # without a turntable: where the part's support is
      translation: [0.55, 0, 0]
      rotation: [0, 0, 0]
  turntable_from_part:
    translation: [0, 0, 0.01]     # the 10 mm plate on the table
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
  # two glints on the brackets' fronts beside their targets (on the bright plate top a glint would
  # not stand out), not patches
  reflections: [0.671, 0.335, 0.05, 0.671, -0.235, 0.05]
  reflection_radius: 0.006
