# The eye-in-hand experiment of demo-eye-in-hand.yaml, then the converged pose held armed for
# VIGOR_HOLD_S seconds (default 600): the controller's watchdog must not stop the arm while other
# work loads the host (issue 12: run a `cmake --build` with -j2 beside it). No recorder: ten
# minutes of images would fill the disk. Its exit code is the launch's: 0 only if the arm stayed
# armed through the hold.
#   VIGOR_RUN_DIR=/tmp/soak vigor launch deploy/cell-eye-in-hand.yaml deploy/soak-eye-in-hand.yaml
name: soak
processes:
  - name: eye_in_hand_demo
    command: eye_in_hand_demo
    ready: started
    completes_launch: true
    args: [--hold, "${VIGOR_HOLD_S:-600}"]
