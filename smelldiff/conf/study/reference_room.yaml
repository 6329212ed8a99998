# The geometry study of the reference room (smelldiff.eval.correction.study.StudyConfig; the one place
# for these settings). Sources on a 0.5 m lattice, 0.3 m clear of walls and obstacles, at
# z = 0.5 m; every inlet setting sees the same positions (the split is by position).
_target_: smelldiff.eval.correction.study.StudyConfig
world: reference_room
inlets: [0.1, 0.5, 1.0]     # m/s, the paper's settings
spacing: 0.5                # m
margin: 0.3                 # m
z: 0.5                      # m
gas: ethanol                # the paper's reference case
physics: filament           # filament | mean_field
obstacle_mode: gaden        # filament walls: gaden (skip-move) | slide
dt: 0.05                    # s; 1.0 m/s inlet peaks near 1.24 m/s, so dt <= 0.08 s
averaging: {duration: 180.0, spin_up: 60.0, sample_every: 1.0}    # s, time-averaged field
sweep: {speed: 0.5, sample_rate: 2.0, spin_up: 60.0, sensor: pid}  # the e-nose sweep
lane_spacing: 0.5           # m, serpentine sweep
local_look: null            # a second look after the sweep, dwelling around its smoothed peak:
                            # {radius: m, spacing: m, dwell: s} (smelldiff.sensing.local_look)
smoothing_sigma: 0.25       # m, smoothed peaks
flow: {}                    # {}: the built-in solver (or its settings); or a conf/flow/ entry's name, e.g. openfoam
seed: 0
lattice_offset: 0.0         # m, shifts the lattice in x and y (0.25: the positions between the 0.5 m lattice's)
maps: false                 # keep each configuration's sweep map and plane beside its record (whole-map matching)
