name: hydrogen_sulfide
display_name: hydrogen sulfide
formula: H2S
specific_gravity: 1.19        # standard value; not in GADEN
synonyms: [H2S, sewer gas, hydrogen sulphide, rotten egg gas]
description: >-
  Hydrogen sulfide, a toxic gas slightly heavier than air with the smell of rotten eggs: sewers,
  drains, manure pits, wastewater plants and sulfur springs.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "rotten egg smell"
  - "sewer gas from drains, manholes and sewers"
  - "sewage treatment works and wastewater pits"
  - "septic tanks and cesspits"
  - "sour gas and sour crude oil wells"
  - "oil refinery sulfur recovery and desulphurisation"
  - "kraft pulp and paper mills"
  - "tanneries and leather processing"
  - "hot springs, volcanoes and geothermal plants"
  - "stagnant ponds, swamps and rotting organic matter"
  - "H2S personal gas monitor"
  - "smell disappears because it paralyses the sense of smell"
  - "sulphurous stench of bad eggs"
  - "smelly drains and old plumbing"
  - "manure pits and biogas before scrubbing"
  - "heavy toxic gas that collects in low places"
  - "fart-like stink"
  - "sewer pumping station and lift station"
