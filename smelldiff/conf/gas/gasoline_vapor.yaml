name: gasoline_vapor
display_name: gasoline vapour
formula: C4-C12 hydrocarbons
specific_gravity: 3.4         # typical for gasoline vapour (range about 3 to 4); not in GADEN
synonyms: [gasoline, petrol, petrol vapour, gasoline vapour, fuel vapour, benzine]
description: >-
  Gasoline vapour, the heavy petrol smell of car fuel that pools near the floor: fuel cans,
  spilled petrol, fuel tanks and filling stations.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "petrol station, filling station and fuel pump forecourt"
  - "jerry can or fuel can of petrol"
  - "car fuel tank and fuel line leak"
  - "lawnmower, chainsaw and small engine fuel"
  - "outboard motor and boat bilge fumes"
  - "motorbike and car carburettor"
  - "refinery and fuel tank farm"
  - "tanker truck unloading and fuel depot"
  - "spilled petrol with a rainbow sheen on water"
  - "heavy fuel vapour that creeps along the floor"
  - "hydrocarbon vapour detector"
  - "unleaded and diesel fuel"
  - "garage workshop smelling of fuel"
  - "generator refuelling"
  - "solvent smell of gasoline, benzene and hydrocarbons"
  - "motor spirit"
  - "gas can for the mower"
  - "fuel spill"
  - "the forecourt smell of a petrol station"
