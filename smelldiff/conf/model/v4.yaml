# v4 (ours): local map context. A convolutional encoder, run once per request, turns the 4 x 60 x 100
# map [C, A, O, clearance] (+ coordinate channels) into 32 feature channels at half resolution
# (stride 2, then residual blocks of dilation 1, 2, 4, 8: a receptive field wider than the room);
# every denoising step reads those features and the raw map bilinearly at each noisy waypoint, adds
# the waypoint, g - x and x - s, and runs four residual temporal-conv blocks of 64 channels
# (Conv1d k = 5, GroupNorm 8, Mish) conditioned on the step embedding plus a pooled map / endpoint
# context. Sized by held-out validity (see the release's metadata and curves).
_target_: smelldiff.diffusion.lightning_module.DiffusionPlannerModule
architecture: v4
map_size: [60, 100]
map_inputs: [concentration, auxiliary, occupancy, clearance]
network: {horizon: 32, in_channels: 4, features: 32, dilations: [1, 2, 4, 8], channels: 64, time_dim: 64,
          emb_dim: 128, n_blocks: 4, kernel: 5}
n_steps: ${diffusion.n_steps}
beta_start: ${diffusion.beta_start}
beta_end: ${diffusion.beta_end}
lr: 1.0e-3
weight_decay: 1.0e-4
warmup_steps: 500
ema_decay: 0.999
inpaint_training: true
sample_every_n_epochs: 1
val_sample_size: 128
seed: ${seed}
compile: false         # torch.compile the training network (nn.Module.compile; the EMA copy stays eager)
