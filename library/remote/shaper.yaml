# The network shaper between the robot's and the operator station's LCM networks
# (docs/remote.md explains every key). Both endpoints read this same file.

target_bps: 95000          # the fallback rate: at the start and 60 s after the last change
fragment_bytes: 1000       # largest payload of one datagram (22 header bytes come on top)
expected_loss: 0.05        # FEC sends ceil(k / 0.95) fragments for k
min_fragments: 3           # a protected message goes out in at least 3 fragments (the DRC's)
disallow_change_s: 10      # no rate change within 10 s of the last one
fallback_s: 60             # back to target_bps 60 s after the last change
keepalive_s: 0.5           # a timing datagram when nothing else was sent for this long

bands:                     # one-way latency -> the rate to send at (95 % of the link's)
  - {name: 1mbps-50ms, latency_s: 0.05, rate_bps: 950000}
  - {name: 100kbps-500ms, latency_s: 0.5, rate_bps: 95000}

channels:
  # robot -> station
  ROBOT_STATE:          {from: robot, mode: decimate, hz: 4, priority: 5, coding: zstd}
  SCT_STATUS:           {from: robot, mode: latest, priority: 5}
  SCT_EVENT:            {from: robot, mode: always, priority: 4, queue: 64, coding: zstd, fec: true}
  SCT_GUIDANCE:         {from: robot, mode: decimate, hz: 10, priority: 5, coding: zstd}  # shared control only
  SCT_PLAN:             {from: robot, mode: latest, priority: 3, coding: lzma, fec: true}  # the executing plan, when a station asks
  STOP_ACK:             {from: robot, mode: always, priority: 7, queue: 8}
  ROBOT_HEARTBEAT:      {from: robot, mode: latest, priority: 6}
  AFFORDANCE_UPDATE:    {from: robot, mode: always, priority: 3, queue: 16, coding: zstd}
  PROCESS_STATUS:       {from: robot, mode: always, priority: 2, queue: 8, coding: zstd}  # each host's agent, 1 Hz
  SHAPER_STATS_ROBOT:   {from: robot, mode: latest, priority: 1, coding: zstd}
  CAMERA:               {from: robot, mode: latest, priority: 0}  # JPEG: coding gains nothing
  MOTION_REQUEST:       {from: robot, mode: latest, priority: 4, coding: zstd, fec: true}  # repeated until decided
  # station -> robot
  STOP:                 {from: station, mode: always, priority: 7, queue: 8}
  STATION_HEARTBEAT:    {from: station, mode: latest, priority: 6}
  SHARED_INPUT:         {from: station, mode: latest, priority: 5}
  OPERATOR_COMMAND:     {from: station, mode: always, priority: 5, queue: 16, fec: true}
  PLAN:                 {from: station, mode: latest, priority: 3, coding: lzma, fec: true}
  AFFORDANCE_EDIT:      {from: station, mode: always, priority: 3, queue: 16, coding: zstd}
  PROCESS_COMMAND:      {from: station, mode: always, priority: 4, queue: 16, fec: true}
  SHAPER_STATS_STATION: {from: station, mode: latest, priority: 1, coding: zstd}
