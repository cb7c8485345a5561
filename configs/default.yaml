# AHEAD service defaults. Every key is optional; `ahead serve --help` lists the flags that override them.
server:
  host: 127.0.0.1        # loopback only; a LAN address needs auth_token (or --insecure)
  port: 8765
window:
  frames: 30             # T (paper III-A.1)
  seconds: 0.5
  max_gap_s: 0.1
scene: scenes/tabletop.yaml
intent:
  type: ahead            # the learned model (weights/README.md); `nearest` is the paper's baseline
  object_model: weights/ahead-object.onnx
  slot_model: weights/ahead-slot.onnx
  threads: 1             # onnxruntime intra-op threads: one is fastest at batch 1
robot: null              # no robot plugin is built yet: the service predicts intent only
recording:
  enabled: true
  dir: recordings
  flush_interval_s: 0.5
calibration:             # headset world -> robot base, see docs/protocol.md "Frames"
  translation: [0.0, 0.0, 0.0]
  rotation: [0.0, 0.0, 0.0, 1.0]
thresholds:              # from `ahead eval --write-config`; read by the controller
  object: {d_top1: null, d_top3: 0.125}
  slot: {d_top1: 0.225, d_top3: 0.275}
  source: "bench/results/eval/thresholds.json (ahead eval, 5-fold LOSO)"
