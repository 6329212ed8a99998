name: helium
display_name: helium
formula: He
specific_gravity: 0.138       # GADEN
synonyms: [He, balloon gas]
description: >-
  Helium, an inert, odourless, very light gas that rises quickly: the gas used to fill party
  balloons and airships, stored in pressurised cylinders.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "party balloon inflation and balloon filling cylinder"
  - "birthday balloons and balloon shops"
  - "airships, blimps and weather balloons"
  - "MRI scanner magnet quench and cryogen vent"
  - "liquid helium cryostat and dewar boil-off"
  - "superconducting magnets in a physics lab"
  - "leak testing and leak detection with a mass spectrometer"
  - "inert shielding gas for TIG welding"
  - "heliox breathing gas for deep diving"
  - "noble gas, odourless, colourless and non-toxic"
  - "very light gas that rises to the ceiling"
  - "makes your voice high and squeaky"
  - "oxygen depletion alarm from an inert gas leak"
  - "carrier gas for gas chromatography"
  - "pressurised gas cylinder of an inert gas"
  - "rocket fuel tank pressurisation"
  - "floating balloons"
