# The goal-transfer demo of demo-fixed-stereo.yaml on the GigE Vision cell of
# cell-fixed-stereo-gige.yaml: the workpiece moved and the rig swung in both gige_sim instances
# (each renders one camera of the same world), the frames through Aravis and camera_gige.
#   vigor launch deploy/cell-fixed-stereo-gige.yaml deploy/demo-fixed-stereo-gige.yaml
# (in a network namespace whose lo carries 127.0.0.2 and 127.0.0.3: docs/fixed-stereo.md)
name: demo-fixed-stereo-gige
processes:
  - name: recorder
    command: vigor_record
    pass_name: false
    ready: started
    required: false
    args: [-o, "${VIGOR_RUN_DIR}/demo-fixed-stereo-gige.mcap", --exclude, "camera/*"]
  - name: fixed_stereo_demo
    command: fixed_stereo_demo
    ready: started
    completes_launch: true
    args: [--goal, transfer, --seed, "${VIGOR_DEMO_SEED:-1}",
           --world, "gige_sim_left,gige_sim_right"]
