# The control PC of the simulated eye-in-hand cell (paper §2): the VME-side controller simulator
# and the robot gateway. With deploy/vision-pc.yaml on the vision PC it is the cell of
# cell-eye-in-hand.yaml on two hosts (docs/deployment.md, "Two machines"); on a real cell the
# controller is the robot's own and robot_sim is left out.
#   vigor launch --dds-profiles deploy/dds/control-pc.xml deploy/control-pc.yaml
name: control-pc
processes:
  - name: robot_sim
    command: robot_sim
    restart: on-failure   # each process: a crash costs a restart (the gateway comes up disarmed)
    # SCHED_FIFO for the whole process: robot_sim has no DDS threads to compete with its cycle
    realtime_priority: 50
    pass_name: false     # not a DDS component: no --name, no heartbeat
    ready: started
    args: [--config, "${LAUNCH_DIR}/config/eye-in-hand-cell.yaml",   # the world it simulates
           --set, "link.port=${VIGOR_CONTROLLER_PORT:-30010}"]   # watchdog: 5 missed cycles of 4 ms (the default)
  - name: robot_gateway
    command: robot_gateway
    restart: on-failure
    args: [--set, "controller.port=${VIGOR_CONTROLLER_PORT:-30010}",
           # a State 100 ms late means a lost link (default 50 ms; slack for a loaded 2-core PC)
           --set, controller.state_timeout_ms=100,
           # the thread answering the controller's 4 ms cycles runs SCHED_FIFO (default: normal)
           --set, controller.realtime_priority=50,
           # slow operator moves, so that the tracker follows them
           --set, move.speed_fraction=0.01]
