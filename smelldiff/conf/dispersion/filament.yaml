# GADEN-style filament model: smelldiff.dispersion.filaments.FilamentConfig. Its fields and their
# defaults are documented in that dataclass, the one place for them; a suite composes this group
# (`- /dispersion@filament: filament`) and sets only what it changes, e.g. `filament: {dt: 0.05}`.
_target_: smelldiff.dispersion.filaments.FilamentConfig
