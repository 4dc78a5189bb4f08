# The simulated eye-in-hand cell of paper §2 on one machine: the VME-side controller simulator,
# the robot gateway (control-pc.yaml), the simulated camera, the edge tracker and the pose servo
# (vision-pc.yaml), started in that order.
#   vigor launch deploy/cell-eye-in-hand.yaml            (then drive it with `vigor op`)
# Needs VIGOR_RUN_DIR (where the taught target is kept), e.g. VIGOR_RUN_DIR=/tmp/cell.
name: eye-in-hand
include: [control-pc.yaml, vision-pc.yaml]
