# The RX90 effector's four reflective control patches (paper §3), in the flange frame (origin at
# the flange's centre, z out of the flange along the tool, x and y as the flange's marks). They sit
# on a dark plate in front of the torch, facing the fixed stereo rig when the arm is near its ready
# pose; patch 3 stands 30 mm proud of the plate on a post, so that the four are not coplanar and
# the effector's pose from one camera is well defined. Every pairwise distance differs from every
# other by at least 6 mm (62.8 ... 127.4 mm): the layout has no symmetry, which is how the tracker
# tells the look-alike patches apart.
#
#   Seen from the rig (looking along -normal); plate axes u = flange y (to the right),
#   w = normal x u (up); mm from the plate centre c = (-60, 0, 80) mm in the flange frame:
#
#            w
#            ^   (4) -20,55
#            |                    (3) 35,50  on a 30 mm post
#            |
#          --c---------------------> u
#            |
#     (1) -50,-40            (2) 60,-30
#
# Read by stereo_sim (what it draws), marker_tracker (how it identifies them), ibvs_servo (depth
# from one camera) and vigor calibrate-rig. A drawing is a belief too: the same file for the
# simulator and the servo means the effector is built as drawn.
patches:
  positions: [-0.0764, -0.0500, 0.1165,    # 1
              -0.0723,  0.0600, 0.1074,    # 2
              -0.0668,  0.0350, 0.0221,    # 3 (on its post)
              -0.0374, -0.0200, 0.0298]    # 4
  radius: 0.008       # m: 7 px at 2 m with the rig's 1800 px lenses
  normal: [-0.9119, 0.0, -0.4104]   # the direction they face, flange frame
