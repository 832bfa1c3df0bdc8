# The split deployment on one machine: the emulated link, the two shaper endpoints, the robot
# side, the headless operator station, and a recorder per side (docs/remote.md explains the
# keys). `costeer launch library/remote/one-machine.yaml` starts it all, one supervisord per
# (side, host), each with its process agent; `costeer processes` shows every process from the
# station's side of the link. On two machines, launch `--side robot` on the robot's and
# `--side station` on the operator's, and drop the link (the network is the link).
name: one-machine
run_dir: runs/one-machine        # supervisord's files per side-host, and logs/ (recordings)

sides:
  robot:
    lcm: "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
    processes:
      link:
        command: costeer link --band 100kbps-500ms --quiet
        host: robot-pc
        group: comms
        restart: always
      shaper:
        command: costeer shaper --side robot --lcm {lcm} --quiet
        host: robot-pc
        group: comms
        restart: always
      robot:
        command: costeer robot --lcm {lcm} --log {log_dir}/robot.jsonl
        host: robot-pc
        group: robot
        restart: on-failure       # a crash restarts it; the event log is appended to
      recorder:
        command: costeer record --lcm {lcm} --out {log_dir}/robot.lcmlog
        host: robot-pc
        group: logging
        restart: always
  station:
    lcm: "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304"
    processes:
      shaper:
        command: costeer shaper --side station --lcm {lcm} --quiet
        host: operator-pc
        group: comms
        restart: always
      station:
        command: costeer station --lcm {lcm} --quiet --timeout 600
        host: operator-pc
        group: operator
        restart: never            # plans demo 1, sends it, watches it run, exits
        start_s: 0
      recorder:
        command: costeer record --lcm {lcm} --out {log_dir}/station.lcmlog
        host: operator-pc
        group: logging
        restart: always
