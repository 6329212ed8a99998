name: methane
display_name: methane
formula: CH4
specific_gravity: 0.5537      # GADEN
synonyms: [natural gas, CH4, marsh gas, fire damp, biogas]
description: >-
  Methane, the main component of natural gas: a light, odourless fuel gas that rises; leaks
  come from gas pipes, boilers, stoves and meters and are usually smelled through the added
  rotten-egg odorant.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "natural gas leaking from a gas pipe or mains supply"
  - "a gas boiler or water heater leak"
  - "a gas cooker, hob or stove left on"
  - "the gas meter and gas supply valve"
  - "a gas-fired heater, furnace burner or pilot light"
  - "a gas grill or gas oven in a kitchen"
  - "the odorised mains gas with its added mercaptan smell"
  - "flammable gas alarm or LEL explosive gas detector"
  - "landfill gas and landfill vents"
  - "biogas from an anaerobic digester or sewage digester"
  - "manure, slurry pits and cattle barns"
  - "marsh gas bubbling from swamps and wetlands"
  - "firedamp in coal mines"
  - "a light flammable gas that rises to the ceiling"
  - "fuel gas for heating and cooking"
  - "gas pipeline, compressor station or gas distribution network"
  - "a hissing gas pipe damaged by digging"
  - "methane from rice paddies and rotting vegetation"
  - "the gas fireplace"
  - "a gas leak smell in the house"
  - "the gas hob burner"
  - "LNG and CNG fuel tanks"
