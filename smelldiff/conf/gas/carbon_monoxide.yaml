name: carbon_monoxide
display_name: carbon monoxide
formula: CO
specific_gravity: 0.967       # GADEN
synonyms: [CO, carbon monoxide gas]
description: >-
  Carbon monoxide, a colourless, odourless toxic gas close to air in density: exhaust from
  burning fuel, car engines running in a closed garage, faulty furnaces and blocked chimneys.
cues:                         # where, what, how it smells, alarms, slang (grounding ensembles, BM25)
  - "CO alarm beeping"
  - "carbon monoxide detector"
  - "odourless colourless poisonous gas, the silent killer"
  - "headache, dizziness, drowsiness and nausea from poisoning"
  - "incomplete combustion of fuel"
  - "car exhaust in a closed garage"
  - "engine idling indoors"
  - "petrol generator running indoors or in a basement"
  - "blocked chimney or flue"
  - "faulty boiler or gas fire"
  - "yellow or orange burner flame instead of blue"
  - "soot stains around a heater"
  - "charcoal barbecue or brazier used indoors"
  - "wood burning stove or fireplace with poor draught"
  - "forklift or vehicle exhaust in a warehouse or loading dock"
  - "blast furnace gas and steelworks"
  - "syngas and coal gasification"
  - "kerosene or paraffin heater"
  - "smoke from a fire"
  - "exhaust fumes from engines and lawnmowers"
  - "carbon monoxide poisoning while asleep"
  - "coke ovens and coking plants"
