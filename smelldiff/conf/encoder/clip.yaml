# open_clip ViT-B-32 text tower (512-d); needs a local checkpoint file (nothing is downloaded).
_target_: smelldiff.graph.encoders.CLIPEncoder
pretrained: null    # /path/to/open_clip_ViT-B-32.pt
model_name: ViT-B-32
