name: gasoline_vapor
display_name: gasoline vapour
formula: C4-C12 hydrocarbons
specific_gravity: 3.4         # typical for gasoline vapour (range about 3 to 4); not in GADEN
synonyms: [gasoline, petrol, petrol vapour, gasoline vapour, fuel vapour, benzine]
description: >-
  Gasoline vapour, the heavy petrol smell of car fuel that pools near the floor: fuel cans,
  spilled petrol, fuel tanks and filling stations.
