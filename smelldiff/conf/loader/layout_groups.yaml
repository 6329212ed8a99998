# The training loader over the composed data set (conf/data/) at the model's map input: batches
# made of groups of one layout's trajectories (smelldiff.diffusion.datamodule.ProceduralDataModule,
# whose fields and defaults are the one place for batch_size (256), group_size (1), augment (true,
# reflections in x and y) and num_workers (0)). Change one with, e.g., +loader.batch_size=16, or in
# an experiment file: loader: {group_size: 16}.
_target_: smelldiff.diffusion.datamodule.ProceduralDataModule
dataset: ${data}
map_size: ${model.map_size}     # the model's map input (H, W)
map_inputs: ${model.map_inputs}
