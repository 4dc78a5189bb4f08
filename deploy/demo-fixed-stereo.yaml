# The paper's fixed-stereo repeatability experiment (§4.1) on the cell of cell-fixed-stereo.yaml:
# register the patches' image position, move away, arm, servo home in the images, report. Its
# exit code is the launch's.
#   vigor launch deploy/cell-fixed-stereo.yaml deploy/demo-fixed-stereo.yaml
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
