# Training settings of the shipped relational models (ahead/model/relational.py), `ahead train --config`.
# The data is the broad synthetic mix (issue 11): 48 `broad:` participants, 20-120 Hz, rigid and tracked
# hands, paper / wide / tray / shelf / box layouts (docs/data.md, `make weights`).
dataset: data/broad
model:
  kind: relational
  dim: 128                 # D, as the paper
  heads: 4
  hidden: 128
  dropout: 0.1
  relational_layers: 2     # self-attention between the candidate tokens
  keyframes: 6
  position_scale: 10.0
batch_size: 128
micro_batch: 128           # the relational model is small: one forward pass per batch
epochs: 400                # in practice early stopping or max_minutes ends the run
max_minutes: 30
epoch_stride: 10           # an epoch is every 10th window of each episode, a new offset each epoch
lr: 0.002
weight_decay: 0.0001
warmup: 0.03
patience: 40              # epochs (~20 s each) without a better validation loss
val_fraction: 0.1
bf16: false                # fp32: bf16 autocast gives no speed to a model this small
threads: 1
seed: 0
augment:
  yaw_deg: 45.0
  joint_noise_m: 0.002
  permute: true
