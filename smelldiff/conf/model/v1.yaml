# v1 (paper): the 3 x 60 x 100 map pooled into one condition vector (strided convs 16/32/64 and
# adaptive average pooling to 3 x 5, then Linear to 128), with start, goal and a 64-d sinusoidal
# step embedding (MLP to 128); the flattened 32 x 2 trajectory through three residual MLP blocks
# of width 256.
_target_: smelldiff.diffusion.lightning_module.DiffusionPlannerModule
architecture: v1
map_size: [60, 100]
map_inputs: [concentration, auxiliary, occupancy]
network: {horizon: 32, width: 256, map_channels: [16, 32, 64], pool: [3, 5], cond_dim: 128, time_dim: 64, n_blocks: 3}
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
