name: chlorine
display_name: chlorine
formula: Cl2
specific_gravity: 2.48        # GADEN
synonyms: [Cl2, bleach gas, chlorine gas]
description: >-
  Chlorine, a heavy yellow-green gas that sinks: the sharp swimming-pool and bleach smell from
  pool water treatment, disinfectant tanks and cleaning chemicals.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "swimming pool water treatment and pool plant room"
  - "pool chemicals, chlorinator and dosing pump"
  - "bleach and household cleaning chemicals"
  - "mixing bleach with acid or ammonia cleaners"
  - "water purification and drinking water disinfection at the waterworks"
  - "a heavy greenish-yellow gas that sinks to the floor"
  - "sharp irritating smell that stings the eyes and makes you cough"
  - "chlorine cylinders and ton containers"
  - "chlor-alkali plant and salt electrolysis"
  - "PVC and plastics manufacturing"
  - "paper pulp bleaching"
  - "hot tubs, spas and leisure centre pools"
  - "disinfectant and sanitiser tanks"
  - "toxic gas detector for halogens"
  - "laundry bleach room"
  - "the smell of a public swimming pool"
  - "wastewater disinfection"
  - "a yellow-green toxic cloud"
  - "chlorine gas used as a chemical weapon"
  - "pool shock granules"
  - "toilet cleaner mixed with limescale remover or descaler"
