# The paper's eye-in-hand experiment (§2.5.2) on the cell of cell-eye-in-hand.yaml: teach by
# showing, move away, arm, servo home, report. Its exit code is the launch's.
#   vigor launch deploy/cell-eye-in-hand.yaml deploy/demo-eye-in-hand.yaml
name: demo
processes:
  - name: recorder     # keeps the run for diagnosis: vigor bag info / vigor play / vigor topic
    command: vigor_record
    pass_name: false
    ready: started
    required: false
    args: [-o, "${VIGOR_RUN_DIR}/demo.mcap"]
  - name: eye_in_hand_demo
    command: eye_in_hand_demo
    ready: started
    completes_launch: true
