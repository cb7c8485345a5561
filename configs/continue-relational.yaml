# Continuing the shipped relational models on a new training mix (issue 22: the realism traits of
# docs/operator.md), `ahead train --init weights/ahead-object.pt --config configs/continue-relational.yaml`.
# The model is the checkpoint's (no `model:` block). Between training from scratch
# (configs/train-relational.yaml, lr 2e-3) and fine-tuning on one person (configs/finetune.yaml, lr 2e-4
# with the encoders at a tenth): the whole network at a quarter of the from-scratch rate, early stopping
# on a tenth of the mix's episodes, at most 20 minutes per model (the two side by side on two cores).
dataset: data/broad
batch_size: 128
micro_batch: 128
epochs: 400
max_minutes: 20
epoch_stride: 10
lr: 0.0005
encoder_lr: 0.5
weight_decay: 0.0001
warmup: 0.03
patience: 12
val_fraction: 0.1
bf16: false
threads: 1
seed: 0
augment:
  yaw_deg: 45.0
  joint_noise_m: 0.002
  permute: true
