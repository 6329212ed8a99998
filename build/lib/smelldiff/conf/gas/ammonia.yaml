name: ammonia
display_name: ammonia
formula: NH3
specific_gravity: 0.597       # standard value; not in GADEN
synonyms: [NH3, ammonia gas, refrigerant R717]
description: >-
  Ammonia, a light gas with a pungent, choking smell: industrial refrigeration plants,
  fertiliser storage, cleaning products and the smell of stale urine.
