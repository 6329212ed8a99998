name: methane
display_name: methane
formula: CH4
specific_gravity: 0.5537      # GADEN
synonyms: [natural gas, CH4, marsh gas, fire damp, biogas]
description: >-
  Methane, the main component of natural gas: a light, odourless fuel gas that rises; leaks
  come from gas pipes, boilers, stoves and meters and are usually smelled through the added
  rotten-egg odorant.
