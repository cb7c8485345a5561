# Fine-tuning a shipped model on a lab's own operators (docs/model.md "Fine-tuning"):
#   ahead train --init weights/ahead-object.pt --dataset DIR --out runs/ft-object.pt
# The model is the checkpoint's (no `model:` block here). A small-data recipe: the decision layers at a
# tenth of the from-scratch rate and the feature encoders at a tenth of that, so a few hundred trials
# adapt the model without unlearning it; early stopping on the person's held-out trials (a fifth of
# the episodes); at most 12 minutes on two cores.
batch_size: 64
micro_batch: 64
epochs: 40
max_minutes: 12
epoch_stride: 4            # an epoch is every 4th window of each trial (a new offset each epoch)
lr: 0.0002
encoder_lr: 0.1            # the encoders at 0.1 x lr (0 freezes them)
weight_decay: 0.0001
warmup: 0.05
patience: 5                # epochs without a better validation loss on the held-out trials
val_fraction: 0.2
val_stride: 2
bf16: false
threads: 2
seed: 0
augment:
  yaw_deg: 45.0
  joint_noise_m: 0.002
  permute: true
