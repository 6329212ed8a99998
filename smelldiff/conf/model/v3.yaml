# v3 (paper): the room resampled to 3 x 64 x 64, all three channels read bilinearly at each noisy
# waypoint; those 3 features, the waypoint and the broadcast start/goal (9 channels, 1x1 conv to
# 16) through six residual temporal-conv blocks (Conv1d k = 5, GroupNorm 8, Mish) conditioned on a
# 64-d sinusoidal step embedding (MLP to 128) plus a start/goal embedding.
_target_: smelldiff.diffusion.lightning_module.DiffusionPlannerModule
architecture: v3
map_size: [64, 64]
map_inputs: [concentration, auxiliary, occupancy]
network: {horizon: 32, channels: 16, time_dim: 64, emb_dim: 128, n_blocks: 6, kernel: 5}
n_steps: ${diffusion.n_steps}
beta_start: ${diffusion.beta_start}
beta_end: ${diffusion.beta_end}
lr: 1.0e-3
weight_decay: 1.0e-4
warmup_steps: 200
ema_decay: 0.995
inpaint_training: true
sample_every_n_epochs: 1
val_sample_size: 64
seed: ${seed}
compile: false         # torch.compile the training network (nn.Module.compile; the EMA copy stays eager)
