# Training settings for `ahead train` and `ahead eval` (ahead/model/train.py: TrainConfig).
# Every key is optional; override any with --set KEY=VALUE (e.g. --set max_minutes=10).
dataset: data/paper        # `ahead dataset generate --participants 5 --scenes 40 --trials 5 --out data/paper`
model:                     # paper III-C: D=128, 4 heads, MLP hidden 128, ReLU, dropout 0.1
  dim: 128
  heads: 4
  hidden: 128
  dropout: 0.1
  fusion_layers: 1
  norm_first: true         # pre-norm blocks: train faster from scratch
  position_scale: 10.0     # positions in decimetres: centimetre gaps between objects become visible
batch_size: 100            # B of the paper
micro_batch: 25
epochs: 40                 # in practice max_minutes ends the run
max_minutes: 6             # per model: `ahead eval --jobs 2` trains 5 folds x 3 models in 45 min
epoch_stride: 10           # an epoch is every 10th window of each episode, a new offset each epoch
lr: 0.002
weight_decay: 0.0001
patience: 4
val_fraction: 0.1
bf16: false               # fp32: this CPU has no native bf16; autocast made training ~1.3x slower (bench/train.py)
seed: 0
augment:
  yaw_deg: 45.0             # about the head's up axis: people turn their heads differently
  joint_noise_m: 0.002
  permute: true
