# AHEAD service defaults. Every key is optional; `ahead serve --help` lists the flags that override them.
server:
  host: 127.0.0.1        # loopback only; a LAN address needs auth_token (or --insecure)
  port: 8765
  # auth_token: null          # clients must send it in hello (at least 8 characters); --auth-token
  # insecure: false           # allow a non-loopback bind without a token; --insecure
  # tls_cert: null            # PEM certificate: with tls_key serves https:// and wss://; --tls auto makes one
  # tls_key: null
  # allowed_origins: []       # browser pages on other origins that may open the WebSocket (scheme://host[:port])
  # max_message_bytes: 65536  # larger messages are refused
  # max_rate_hz: 400          # sustained messages per second per connection
  # rate_burst_s: 5           # ...with bursts of max_rate_hz x rate_burst_s (a backlog after a Wi-Fi drop)
  # max_observers: 4          # browsers / dashboards watching at once
  # hello_timeout_s: 10       # a connection without an accepted hello by then is closed
  # max_pending: 64           # connections without an accepted hello, in all: a newer one evicts the oldest
  # max_pending_per_address: 16  # ... and from one address (its own oldest; closed with 1013)
  # fragment_timeout_s: 5     # a message still unfinished this long after its first frame closes its connection
  # max_send_buffer_bytes: 262144  # a message to a client that holds more unsent is dropped and counted
  # max_clock_jump_s: 5       # a frame's t further ahead of the previous frame is refused (timestamp_jump)
  # operator_hz: 30           # observers get the operator's head and hand this often (0: never)
  # shed_frames: true         # frames that back up: only the newest is handled (the rest recorded as shed)
  # overload_window_s: 1      # the overload rule's window of frames, seconds...
  # overload_shed_share: 0.25 # ...overloaded (a `load` message) when this share of it was shed, or a frame
  #                           #   was older than controller.hold_after_s (the arm holds); recovered after a calm window
window:
  frames: 30             # T (paper III-A.1)
  seconds: 0.5
  max_gap_s: 0.3          # tracking gaps up to this are interpolated; longer ones hold (docs/client.md)
scene: scenes/tabletop.yaml
intent:
  type: ahead            # the learned model (weights/README.md); `goal` needs no weights; `nearest` is the paper's baseline
  object_model: weights/ahead-object.onnx
  slot_model: weights/ahead-slot.onnx
  threads: 1             # onnxruntime intra-op threads: the relational models are small, one is faster
  smooth_s: 0.05         # average of log-probabilities over frames: Flip ~3x lower for -0.005 Top-1
interface:
  type: headset          # grasps are the headset's events, the robot previews/commits (III-D); the study's: ui | dwell | follow
robot: null              # none: predict intent only; `--robot sim` (MuJoCo UR10e) adds the controller
#   physics: thread         # sim, wall clock: step and film in a thread of its own, off the frame path
#                           #   (MuJoCo frees the GIL); loop: on the event loop, frames wait (for comparison)
#   video: session.mp4      # sim: film the session (1280x720, 30 frames/s of simulated time); --video FILE
#   video_size: [1280, 720]  # sim: width, height in pixels (software GL renders one in ~56 ms: the real-time
#                            #   simulator then slips behind the wall clock; `ahead demo --speed 0` does not;
#                            #   physics: thread renders on one core, LP_NUM_THREADS=0, unless set)
#   video_camera: operator   # sim: the operator's eyes across the table; behind | front | top
controller:              # the preview/commit policy (III-D); distances come from `thresholds`
  latch: 0.65            # a hypothesis is latched above this probability...
  switch_s: 0.1          # ...and replaced only after a challenger stays above it this long
  r_nbr: 0.3             # preview neighbourhood: Top-3 nearest within this radius, metres
  # neighbours: 3        # ...the Top-k of that neighbourhood (the target included)
  # leave_s: 0.1         # a commit is dropped once the palm stays beyond d_top3 this long, seconds
  commit_p: 0.95         # ours: a commit also needs the latched target this probable now (docs/controller.md)
  commit_speed: 0.1      # ours: ...and the palm slower than this, m/s (a change of mind redirects a fast hand)
  speed_window_s: 0.1    # the palm's speed is its displacement over this long, seconds
  hold_after_s: 0.1      # no frame from the headset this long (frozen or dead): the arm holds until frames return
recording:
  enabled: true
  dir: recordings
  flush_interval_s: 0.5
calibration:             # headset world -> robot base, see docs/protocol.md "Frames"
  # The robot stands on the table 0.6 m beyond the headset origin and faces the operator: every
  # object and slot of the example and study layouts is then within the UR10e's tool-down reach.
  translation: [0.6, 0.0, 0.0]
  rotation: [0.0, 0.0, 1.0, 0.0]
thresholds:              # from `ahead eval --write-config`; read by the controller
  object: {d_top1: 0.175, d_top3: 0.375}
  slot: {d_top1: 0.175, d_top3: 0.325}
  source: "bench/results/heldout/metrics.json (ahead on val, ahead heldout)"
perception: null         # ArUco object tracking (docs/perception.md), off by default; for a real table:
#   camera: {type: opencv, source: "0"}   # a device index, a URL, a video file or an image folder; also:
#     fps: 30                             #   a file or folder plays at this rate...
#     realtime: true                      #   ...in real time, as a camera would (false: as fast as read)
#     loop: false                         #   ...once (true: starts over at its end)
#   intrinsics: calib/camera.json         # `ahead calibrate camera`, then `ahead calibrate base`
#   markers: configs/markers.yaml         # `ahead markers --scene configs/scenes/tabletop.yaml`
#   rate_hz: 15                           # frames processed per second at most
#   tau_s: 0.15                           # pose filter time constant
#   lost_after_s: 0.5                     # unseen this long: kept at its last pose, flagged
#   rest_on_table: true                   # upright objects slide along the camera ray onto the table (off: 5-23 mm along the ray, docs/perception.md)
#   scene_change_m: 0.01                  # a `scene` update once an object moved this far...
#   scene_change_deg: 5.0                 # ...or turned this much
