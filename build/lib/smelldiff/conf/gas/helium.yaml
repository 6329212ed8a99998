name: helium
display_name: helium
formula: He
specific_gravity: 0.138       # GADEN
synonyms: [He, balloon gas]
description: >-
  Helium, an inert, odourless, very light gas that rises quickly: the gas used to fill party
  balloons and airships, stored in pressurised cylinders.
