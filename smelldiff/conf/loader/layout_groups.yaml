# The training loader over the composed data set (conf/data/): batches made of groups of one
# layout's trajectories, at the model's map input.
_target_: smelldiff.diffusion.datamodule.ProceduralDataModule
dataset: ${data}
map_size: ${model.map_size}     # the model's map input (H, W)
map_inputs: ${model.map_inputs}
group_size: 1                   # trajectories of one layout per batch group (the map is encoded once per group)
batch_size: 256
augment: true                   # random reflections in x and y
num_workers: 0
