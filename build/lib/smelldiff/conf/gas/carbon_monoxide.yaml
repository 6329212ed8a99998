name: carbon_monoxide
display_name: carbon monoxide
formula: CO
specific_gravity: 0.967       # GADEN
synonyms: [CO, carbon monoxide gas]
description: >-
  Carbon monoxide, a colourless, odourless toxic gas close to air in density: exhaust from
  burning fuel, car engines running in a closed garage, faulty furnaces and blocked chimneys.
