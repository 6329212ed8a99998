name: ethanol
display_name: ethanol
formula: C2H5OH
specific_gravity: 1.0378      # GADEN
synonyms: [alcohol, ethyl alcohol, C2H5OH, spirits]
description: >-
  Ethanol vapour, the alcohol smell of spirits, hand sanitiser, solvents and fermentation in a
  brewery or distillery; about as heavy as air.
