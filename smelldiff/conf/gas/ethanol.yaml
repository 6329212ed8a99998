name: ethanol
display_name: ethanol
formula: C2H5OH
specific_gravity: 1.0378      # GADEN
synonyms: [alcohol, ethyl alcohol, C2H5OH, spirits]
description: >-
  Ethanol vapour, the alcohol smell of spirits, hand sanitiser, solvents and fermentation in a
  brewery or distillery; about as heavy as air.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "alcohol vapour from spilled drinks, beer, wine or spirits"
  - "brewery fermentation vessels"
  - "distillery stills and spirit casks"
  - "winery barrel room and wine cellar"
  - "a bar or pub smelling of booze"
  - "hand sanitiser and disinfectant gel"
  - "rubbing alcohol and surgical spirit"
  - "methylated spirits and denatured alcohol"
  - "laboratory solvent and glassware cleaning"
  - "bioethanol fuel and E85 blending"
  - "perfume, cosmetics and aftershave production"
  - "yeast fermentation of sugar and grain mash"
  - "sweet, sharp alcoholic smell"
  - "vodka, whisky or gin"
  - "alcohol burner and spirit stove fuel"
  - "VOC sensor detecting solvent vapours"
  - "printing ink and varnish solvents"
  - "windscreen washer fluid"
  - "liquor storage warehouse"
