name: chlorine
display_name: chlorine
formula: Cl2
specific_gravity: 2.48        # GADEN
synonyms: [Cl2, bleach gas, chlorine gas]
description: >-
  Chlorine, a heavy yellow-green gas that sinks: the sharp swimming-pool and bleach smell from
  pool water treatment, disinfectant tanks and cleaning chemicals.
