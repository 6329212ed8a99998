name: hydrogen_sulfide
display_name: hydrogen sulfide
formula: H2S
specific_gravity: 1.19        # standard value; not in GADEN
synonyms: [H2S, sewer gas, hydrogen sulphide, rotten egg gas]
description: >-
  Hydrogen sulfide, a toxic gas slightly heavier than air with the smell of rotten eggs: sewers,
  drains, manure pits, wastewater plants and sulfur springs.
