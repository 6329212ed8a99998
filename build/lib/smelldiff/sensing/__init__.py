"""Virtual e-nose: sensor models, the serpentine sweep and SweepMaps."""
