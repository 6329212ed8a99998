# open_clip ViT-B-32 text tower (512-d); needs a local checkpoint file (nothing is downloaded),
# given as its pretrained setting (settings and defaults: smelldiff.graph.encoders.CLIPEncoder).
_target_: smelldiff.graph.encoders.CLIPEncoder
