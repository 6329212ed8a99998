# Language evaluation sets (paper Section "Language Grounding"). Kept separate; never pooled.
#
# How they were written: the gas descriptions in conf/gas/*.yaml were written first, from general
# knowledge and the paper's narrative (which names four of its held-out topics: a swimming pool,
# balloon filling, a kitchen stove and closed-garage exhaust), and committed before any query
# set existed. The development and held-out queries below were then written in one pass, before
# any encoder was run on them, and frozen. No description, probe, threshold or NNN parameter was
# changed after seeing results on either set; the held-out set has never been used to choose
# anything. Expected answers are gas names from the catalogue or `air` (no gas).
development:
  - {query: "natural gas leak near the boiler", gas: methane}
  - {query: "swimming pool disinfectant smell", gas: chlorine}
  - {query: "car exhaust in a closed garage", gas: carbon_monoxide}
  - {query: "alcohol vapour from the distillery tanks", gas: ethanol}
  - {query: "the balloon gas cylinder", gas: helium}
  - {query: "petrol smell near the fuel cans", gas: gasoline_vapor}
  - {query: "refrigeration plant ammonia leak", gas: ammonia}
  - {query: "sewer gas from the manhole", gas: hydrogen_sulfide}
  - {query: "fresh clean air, no smell at all", gas: air}
held_out:
  - {query: "go to where the pool chemicals are leaking", gas: chlorine}
  - {query: "find the leak from the party balloon tank", gas: helium}
  - {query: "the gas escaping from the kitchen stove", gas: methane}
  - {query: "exhaust fumes from a car left running in the garage", gas: carbon_monoxide}
  - {query: "it smells like a spilled jerry can of fuel", gas: gasoline_vapor}
  - {query: "a stink like rotten eggs coming up from the drain", gas: hydrogen_sulfide}
  - {query: "a pungent smell from the cold storage refrigeration unit", gas: ammonia}
  - {query: "it smells like a bottle of vodka was knocked over", gas: ethanol}
  - {query: "fumes near the furnace that could poison someone in their sleep", gas: carbon_monoxide}
  - {query: "a choking bleach smell in the laundry room", gas: chlorine}
# Integrated query test: queries against a graph built by the source-estimation sweep (methane,
# chlorine, carbon monoxide). `absent` queries name a gas the graph does not hold.
integrated:
  - {query: "take me to the methane leak", gas: methane}
  - {query: "where is the natural gas coming from", gas: methane}
  - {query: "find the chlorine", gas: chlorine}
  - {query: "the swimming-pool smell", gas: chlorine}
  - {query: "go to the carbon monoxide source", gas: carbon_monoxide}
  - {query: "the exhaust fumes", gas: carbon_monoxide}
  - {query: "find the helium leak", gas: helium, absent: true}
  - {query: "where is the ammonia", gas: ammonia, absent: true}
  - {query: "locate the hydrogen sulfide", gas: hydrogen_sulfide, absent: true}
