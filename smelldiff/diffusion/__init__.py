"""The diffusion planner's network. Inference: schedule, denoisers, sampling, guidance, step
backends and releases. Training (the layer above planning, DESIGN.md "Layers"): the Lightning
module, the data module and distillation, which no inference module imports."""
