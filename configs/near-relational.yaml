# Second continuation of the shipped relational models (issue 22): the windows where the palm is
# 0.10-0.35 m from the true target weigh 3x in the loss. There the controller decides its commit, and
# the models trained on equal weights lost to the goal baseline's velocity heading on every held-out
# set (objects at 0.20-0.30 m: -0.02 to -0.18 Top-1). `ahead train --init weights/ahead-object.pt
# --config configs/near-relational.yaml --out runs/near-object.pt` (and the same for slot).
dataset: data/broad
batch_size: 128
micro_batch: 128
epochs: 400
max_minutes: 16
epoch_stride: 10
lr: 0.0003
encoder_lr: 0.5
weight_decay: 0.0001
warmup: 0.03
patience: 12
val_fraction: 0.1
bf16: false
threads: 1
seed: 0
near_weight: 3.0
near_band_m: [0.10, 0.35]
augment:
  yaw_deg: 45.0
  joint_noise_m: 0.002
  permute: true
