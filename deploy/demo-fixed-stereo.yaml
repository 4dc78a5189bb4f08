# The paper's fixed-stereo experiment with the goal through the projective homography (§3.3-3.4,
# §4.2) on the cell of cell-fixed-stereo.yaml: the reference pair at the taught pose, the robot
# moved away, the workpiece set down elsewhere (a random rigid motion) and the rig swung on its
# stand, the goal computed through H, the servo home; the final errors against the truth (the
# taught pose carried by the workpiece's motion). Its exit code is the launch's.
#   vigor launch deploy/cell-fixed-stereo.yaml deploy/demo-fixed-stereo.yaml
# (deploy/demo-fixed-stereo-registered.yaml: the §4.1 experiment, a registered image position.)
name: demo-fixed-stereo
processes:
  - name: recorder     # keeps the run for diagnosis: vigor bag info / vigor play / vigor topic
    command: vigor_record
    pass_name: false
    ready: started
    required: false
    # the control topics and the points; not the 1024x768 frames (36 MB/s for the pair)
    args: [-o, "${VIGOR_RUN_DIR}/demo-fixed-stereo.mcap", --exclude, "camera/*"]
  - name: fixed_stereo_demo
    command: fixed_stereo_demo
    ready: started
    completes_launch: true
    args: [--goal, transfer, --seed, "${VIGOR_DEMO_SEED:-1}"]
