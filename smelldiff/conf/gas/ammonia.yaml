name: ammonia
display_name: ammonia
formula: NH3
specific_gravity: 0.597       # standard value; not in GADEN
synonyms: [NH3, ammonia gas, refrigerant R717]
description: >-
  Ammonia, a light gas with a pungent, choking smell: industrial refrigeration plants,
  fertiliser storage, cleaning products and the smell of stale urine.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "industrial refrigeration with ammonia, cold stores and freezers"
  - "ice rink refrigeration plant"
  - "refrigerant R717 compressors and pipework"
  - "fertiliser production and anhydrous ammonia tanks on farms"
  - "Haber-Bosch ammonia synthesis"
  - "cat litter and stale urine smell"
  - "livestock barns, poultry houses and manure"
  - "pungent, sharp smell that makes eyes water and takes your breath away"
  - "hair dye and perm chemicals in salons"
  - "household glass and window cleaners"
  - "smelling salts"
  - "selective catalytic reduction and de-NOx systems"
  - "blueprint and diazo copier developer"
  - "food processing and fish freezing plants"
  - "toxic gas alarm in a cold storage warehouse"
  - "brewery and dairy chillers"
  - "cleaning products with ammonia"
  - "a light alkaline gas"
  - "skating rink and ice arena chillers"
  - "AdBlue diesel exhaust fluid, urea dosing on lorries"
