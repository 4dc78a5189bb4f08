# The paper's fixed-stereo repeatability experiment (§4.1) on the cell of cell-fixed-stereo.yaml:
# register the patches' image position, move away, arm, servo home in the images, report (no
# goal transfer: the servo keeps its own taught goal, the gateway needs no goal interlock). Its
# exit code is the launch's.
#   VIGOR_GOAL_SOURCE=taught VIGOR_ARM_INTERLOCKS=none \
#     vigor launch deploy/cell-fixed-stereo.yaml deploy/demo-fixed-stereo-registered.yaml
name: demo-fixed-stereo-registered
processes:
  - name: recorder
    command: vigor_record
    pass_name: false
    ready: started
    required: false
    args: [-o, "${VIGOR_RUN_DIR}/demo-fixed-stereo-registered.mcap", --exclude, "camera/*"]
  - name: fixed_stereo_demo
    command: fixed_stereo_demo
    ready: started
    completes_launch: true
    args: [--goal, registered]
