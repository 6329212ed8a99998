# Protocol-written grounding requests (Build item 1 of the language issue; loaded by
# smelldiff.graph.request_set).
#
# How this set was made. The requests were written in one pass, as a site operator, a caretaker or a
# visitor would phrase them, before any encoder, description or ranking was looked at, and frozen
# here unchanged. For each of the 8 catalogue gases, for air (no gas) and for things outside the
# catalogue (`none`: the grounder must answer "no confident match"), requests were written in the
# styles listed below, most without naming the gas (names, formulas and catalogue synonyms are
# answered symbolically, which is exact and needs no encoder). Misspellings are deliberate.
# The split is not chosen by hand: a request is in the development split when the first byte of the
# SHA-1 of its text is below 103 (about 40 %), otherwise in the test split
# (smelldiff.graph.request_set.split_of). Descriptions, ensembles, synonyms, probe banks, weights and
# thresholds may be informed by the development split only; the test split informs nothing.
#
# style: place | equipment | symptom | colour | alarm | process | slang | misspelling | named
requests:
  # --- methane --------------------------------------------------------------------------------
  - {query: "the gas smell next to the boiler cupboard", gas: methane, style: place}
  - {query: "something is leaking from the kitchen hob", gas: methane, style: equipment}
  - {query: "the cooker was left on without a flame", gas: methane, style: equipment}
  - {query: "the smell around the gas meter", gas: methane, style: equipment}
  - {query: "bubbles and a swampy smell coming off the digester", gas: methane, style: process}
  - {query: "the landfill gas vent", gas: methane, style: process}
  - {query: "the flammable gas alarm in the boiler room went off", gas: methane, style: alarm}
  - {query: "the LEL detector is reading ten percent", gas: methane, style: alarm}
  - {query: "the pilot light went out on the water heater", gas: methane, style: equipment}
  - {query: "the mains gas pipe that the builders hit", gas: methane, style: place}
  - {query: "cow barn slurry pit gas", gas: methane, style: process}
  - {query: "the mercaptan smell from the gas supply", gas: methane, style: symptom}
  - {query: "firedamp in the mine gallery", gas: methane, style: slang}
  - {query: "the stove gas", gas: methane, style: slang}
  - {query: "metane leak", gas: methane, style: misspelling}
  - {query: "the methan detecter is beeping", gas: methane, style: misspelling}
  - {query: "a light gas rising from the gas fired heater", gas: methane, style: equipment}
  - {query: "the gas grill in the canteen", gas: methane, style: place}
  - {query: "the natural gas leak", gas: methane, style: named}
  - {query: "the odourised fuel gas supply line hissing", gas: methane, style: symptom}
  # --- chlorine -------------------------------------------------------------------------------
  - {query: "the plant room under the swimming pool", gas: chlorine, style: place}
  - {query: "the pool dosing pump is leaking", gas: chlorine, style: equipment}
  - {query: "a greenish yellow cloud near the water treatment tanks", gas: chlorine, style: colour}
  - {query: "my eyes sting and it smells like a public pool", gas: chlorine, style: symptom}
  - {query: "the water purification plant cylinder", gas: chlorine, style: process}
  - {query: "someone mixed bleach with an acid cleaner", gas: chlorine, style: process}
  - {query: "the disinfection room at the waterworks", gas: chlorine, style: place}
  - {query: "a heavy yellowish gas lying on the floor", gas: chlorine, style: colour}
  - {query: "the halogen gas detector in the pool plant alarmed", gas: chlorine, style: alarm}
  - {query: "it smells like the leisure centre changing rooms", gas: chlorine, style: place}
  - {query: "the PVC production line leak", gas: chlorine, style: process}
  - {query: "the paper bleaching unit", gas: chlorine, style: process}
  - {query: "chlorene leak by the pool", gas: chlorine, style: misspelling}
  - {query: "it reeks of bleach in here", gas: chlorine, style: symptom}
  - {query: "the hot tub chemicals", gas: chlorine, style: slang}
  - {query: "coughing near the sanitiser tanks of the pool", gas: chlorine, style: symptom}
  - {query: "the clorine gas bottle", gas: chlorine, style: misspelling}
  - {query: "the chlor-alkali electrolysis cells", gas: chlorine, style: process}
  - {query: "the Cl2 tonner", gas: chlorine, style: named}
  - {query: "a sharp chemical swimming smell", gas: chlorine, style: symptom}
  # --- carbon monoxide ------------------------------------------------------------------------
  - {query: "the CO alarm in the hallway is beeping", gas: carbon_monoxide, style: alarm}
  - {query: "people got headaches and drowsy near the old gas fire", gas: carbon_monoxide, style: symptom}
  - {query: "the car engine left idling in the garage", gas: carbon_monoxide, style: place}
  - {query: "the generator running in the basement", gas: carbon_monoxide, style: equipment}
  - {query: "a blocked flue on the boiler", gas: carbon_monoxide, style: equipment}
  - {query: "the forklift exhaust in the warehouse", gas: carbon_monoxide, style: equipment}
  - {query: "the silent killer", gas: carbon_monoxide, style: slang}
  - {query: "an odourless gas from incomplete burning", gas: carbon_monoxide, style: process}
  - {query: "the charcoal barbecue someone brought indoors", gas: carbon_monoxide, style: equipment}
  - {query: "the furnace with the yellow flame instead of blue", gas: carbon_monoxide, style: colour}
  - {query: "soot marks around the heater and people feel sick", gas: carbon_monoxide, style: symptom}
  - {query: "the blast furnace top gas", gas: carbon_monoxide, style: process}
  - {query: "the carbon monoxcide detector", gas: carbon_monoxide, style: misspelling}
  - {query: "carbon monoxid from the water heater", gas: carbon_monoxide, style: misspelling}
  - {query: "the tailpipe fumes in the loading bay", gas: carbon_monoxide, style: place}
  - {query: "the wood stove that is not drawing properly", gas: carbon_monoxide, style: equipment}
  - {query: "the poisonous exhaust from the petrol lawnmower in the shed", gas: carbon_monoxide, style: equipment}
  - {query: "the syngas line at the gasifier", gas: carbon_monoxide, style: process}
  - {query: "the fumes that make you dizzy with no smell at all", gas: carbon_monoxide, style: symptom}
  - {query: "the carbon monoxide leak", gas: carbon_monoxide, style: named}
  # --- ethanol --------------------------------------------------------------------------------
  - {query: "the fermentation tanks in the brewery", gas: ethanol, style: process}
  - {query: "the still room at the whisky distillery", gas: ethanol, style: place}
  - {query: "it smells like a pub floor after a party", gas: ethanol, style: symptom}
  - {query: "the hand sanitiser refill drums", gas: ethanol, style: equipment}
  - {query: "spilled vodka behind the bar", gas: ethanol, style: place}
  - {query: "the booze smell in the wine cellar", gas: ethanol, style: slang}
  - {query: "the solvent used to clean the lab glassware", gas: ethanol, style: process}
  - {query: "the bioethanol fuel blending tank", gas: ethanol, style: process}
  - {query: "the methylated spirit bottle", gas: ethanol, style: equipment}
  - {query: "a sweet boozy vapour from the vats", gas: ethanol, style: symptom}
  - {query: "the winery barrel room", gas: ethanol, style: place}
  - {query: "ethanal or etanol vapour in the lab", gas: ethanol, style: misspelling}
  - {query: "the etanol storage", gas: ethanol, style: misspelling}
  - {query: "the VOC sensor at the perfume bottling line", gas: ethanol, style: alarm}
  - {query: "the spirit warehouse full of casks", gas: ethanol, style: place}
  - {query: "the yeast fermenting the mash", gas: ethanol, style: process}
  - {query: "the bar mop bucket smell of beer and spirits", gas: ethanol, style: symptom}
  - {query: "the rubbing alcohol spill in the clinic", gas: ethanol, style: named}
  - {query: "the clear liquid fuel for the camping burner", gas: ethanol, style: equipment}
  - {query: "the vapour from the cocktail station", gas: ethanol, style: place}
  # --- helium ---------------------------------------------------------------------------------
  - {query: "the party balloon inflation tank", gas: helium, style: equipment}
  - {query: "the MRI scanner quench pipe", gas: helium, style: equipment}
  - {query: "the gas that makes your voice squeaky", gas: helium, style: slang}
  - {query: "the cylinder the birthday balloons were filled from", gas: helium, style: equipment}
  - {query: "the leak test station for the vacuum chamber", gas: helium, style: process}
  - {query: "the weather balloon launch shed", gas: helium, style: place}
  - {query: "the cryostat boil-off vent", gas: helium, style: process}
  - {query: "the airship hangar", gas: helium, style: place}
  - {query: "an inert gas lighter than air that floats balloons", gas: helium, style: symptom}
  - {query: "the mass spectrometer leak detector carrier gas", gas: helium, style: process}
  - {query: "the heluim bottle by the gift shop", gas: helium, style: misspelling}
  - {query: "the balloon gas", gas: helium, style: named}
  - {query: "the diving gas mix for deep dives", gas: helium, style: process}
  - {query: "the liquid cooling dewar venting in the physics lab", gas: helium, style: equipment}
  - {query: "the noble gas used for welding shielding", gas: helium, style: process}
  - {query: "the floating balloons keep escaping from the shop", gas: helium, style: place}
  - {query: "the oxygen depletion alarm near the magnet room", gas: helium, style: alarm}
  - {query: "the helum leak", gas: helium, style: misspelling}
  - {query: "the blimp gas bag", gas: helium, style: slang}
  - {query: "the gas leaking up near the ceiling from the party supplies", gas: helium, style: place}
  # --- gasoline vapour ------------------------------------------------------------------------
  - {query: "the fuel can in the garden shed", gas: gasoline_vapor, style: place}
  - {query: "the smell at the filling station pump", gas: gasoline_vapor, style: place}
  - {query: "a leaking car fuel tank", gas: gasoline_vapor, style: equipment}
  - {query: "the jerrycan for the lawnmower", gas: gasoline_vapor, style: equipment}
  - {query: "it smells like a forecourt", gas: gasoline_vapor, style: symptom}
  - {query: "the rainbow sheen puddle under the motorbike", gas: gasoline_vapor, style: colour}
  - {query: "the gas station smell", gas: gasoline_vapor, style: slang}
  - {query: "the refinery tank farm", gas: gasoline_vapor, style: process}
  - {query: "vapours from the outboard motor fuel", gas: gasoline_vapor, style: equipment}
  - {query: "the hydrocarbon detector at the tanker unloading bay", gas: gasoline_vapor, style: alarm}
  - {query: "the carburettor the mechanic is cleaning", gas: gasoline_vapor, style: process}
  - {query: "the unleaded spill", gas: gasoline_vapor, style: slang}
  - {query: "gasolene fumes in the workshop", gas: gasoline_vapor, style: misspelling}
  - {query: "the petrl can", gas: gasoline_vapor, style: misspelling}
  - {query: "the petrol vapour", gas: gasoline_vapor, style: named}
  - {query: "the chainsaw fuel mix", gas: gasoline_vapor, style: equipment}
  - {query: "heavy fuel vapour creeping along the garage floor", gas: gasoline_vapor, style: symptom}
  - {query: "the generator refuelling point", gas: gasoline_vapor, style: place}
  - {query: "the boat engine bilge", gas: gasoline_vapor, style: place}
  - {query: "the motor spirit storage", gas: gasoline_vapor, style: slang}
  # --- ammonia --------------------------------------------------------------------------------
  - {query: "the cold store refrigeration compressor", gas: ammonia, style: equipment}
  - {query: "the ice rink plant room", gas: ammonia, style: place}
  - {query: "the fertiliser plant", gas: ammonia, style: process}
  - {query: "it smells like a cat litter tray", gas: ammonia, style: symptom}
  - {query: "the stink of stale urine in the stables", gas: ammonia, style: symptom}
  - {query: "the hair dye salon smell", gas: ammonia, style: place}
  - {query: "the window cleaner concentrate", gas: ammonia, style: equipment}
  - {query: "the chicken shed with the eye-watering air", gas: ammonia, style: place}
  - {query: "the SCR de-NOx injection skid", gas: ammonia, style: process}
  - {query: "the blueprint copier developer", gas: ammonia, style: equipment}
  - {query: "the toxic gas alarm at the frozen food warehouse", gas: ammonia, style: alarm}
  - {query: "the anhydrous tank on the farm", gas: ammonia, style: equipment}
  - {query: "amonia leak", gas: ammonia, style: misspelling}
  - {query: "the amonnia refrigerant line", gas: ammonia, style: misspelling}
  - {query: "the smelling salts", gas: ammonia, style: slang}
  - {query: "the R717 valve", gas: ammonia, style: named}
  - {query: "a sharp pungent smell that takes your breath at the fish processing freezer", gas: ammonia, style: symptom}
  - {query: "the Haber process reactor", gas: ammonia, style: process}
  - {query: "the brewery glycol chiller's ammonia side", gas: ammonia, style: named}
  - {query: "the pig barn manure store", gas: ammonia, style: place}
  # --- hydrogen sulphide ----------------------------------------------------------------------
  - {query: "the rotten egg smell in the basement", gas: hydrogen_sulfide, style: symptom}
  - {query: "the drain at the bottom of the wastewater pit", gas: hydrogen_sulfide, style: place}
  - {query: "the manhole the workers opened", gas: hydrogen_sulfide, style: place}
  - {query: "the sour gas well", gas: hydrogen_sulfide, style: process}
  - {query: "the stink from the sewage treatment works", gas: hydrogen_sulfide, style: place}
  - {query: "the septic tank vent", gas: hydrogen_sulfide, style: equipment}
  - {query: "the black sludge in the tannery", gas: hydrogen_sulfide, style: colour}
  - {query: "a smell of bad eggs from the hot spring", gas: hydrogen_sulfide, style: symptom}
  - {query: "the oil refinery sulfur recovery unit", gas: hydrogen_sulfide, style: process}
  - {query: "the personal monitor clipped to my vest says H 2 S", gas: hydrogen_sulfide, style: alarm}
  - {query: "the pulp mill kraft digester", gas: hydrogen_sulfide, style: process}
  - {query: "the smell that vanished after a minute because it knocked out my nose", gas: hydrogen_sulfide, style: symptom}
  - {query: "the farty stench from the pipes", gas: hydrogen_sulfide, style: slang}
  - {query: "hydrogen sulfid near the lift station", gas: hydrogen_sulfide, style: misspelling}
  - {query: "the sulphur stink at the geothermal plant", gas: hydrogen_sulfide, style: place}
  - {query: "the hidrogen sulfide alarm", gas: hydrogen_sulfide, style: misspelling}
  - {query: "the sewer gas", gas: hydrogen_sulfide, style: named}
  - {query: "the swampy sulphurous reek from the stagnant pond", gas: hydrogen_sulfide, style: symptom}
  - {query: "the biogas scrubber upstream of the desulphurisation", gas: hydrogen_sulfide, style: process}
  - {query: "the smelly drains in the old toilets", gas: hydrogen_sulfide, style: place}
  # --- air (no gas) ---------------------------------------------------------------------------
  - {query: "the room where the air is perfectly fresh", gas: air, style: place}
  - {query: "nothing smells here, the air is clean", gas: air, style: symptom}
  - {query: "the well ventilated corner with an open window", gas: air, style: place}
  - {query: "the spot with only clean outdoor air", gas: air, style: place}
  - {query: "where the breeze from outside comes in", gas: air, style: place}
  - {query: "odourless clean air with no contamination", gas: air, style: symptom}
  - {query: "the zone where the detector reads zero", gas: air, style: alarm}
  - {query: "the fresh air intake", gas: air, style: equipment}
  - {query: "just normal air, nothing leaking", gas: air, style: slang}
  - {query: "the clean room with filtered air", gas: air, style: place}
  - {query: "the area the sensors say is all clear", gas: air, style: alarm}
  - {query: "fresh air from the ventilation supply", gas: air, style: equipment}
  - {query: "teh clean air", gas: air, style: misspelling}
  - {query: "the part of the room with no smell whatsoever", gas: air, style: symptom}
  # --- outside the catalogue (no confident match) ---------------------------------------------
  - {query: "the smell of burnt toast", gas: none, style: symptom}
  - {query: "the lavender perfume in the bathroom", gas: none, style: place}
  - {query: "the freshly cut grass outside", gas: none, style: place}
  - {query: "the coffee machine in the staff room", gas: none, style: equipment}
  - {query: "the fish and chips shop smell", gas: none, style: place}
  - {query: "the printer that is overheating", gas: none, style: equipment}
  - {query: "the new carpet smell", gas: none, style: symptom}
  - {query: "the popcorn machine", gas: none, style: equipment}
  - {query: "the scented candles on the shelf", gas: none, style: equipment}
  - {query: "the curry someone is reheating", gas: none, style: process}
  - {query: "the wet dog in the hallway", gas: none, style: symptom}
  - {query: "the bakery oven with fresh bread", gas: none, style: place}
  - {query: "the rose garden", gas: none, style: place}
  - {query: "where did I leave my keys", gas: none, style: slang}
  - {query: "the pine forest air freshener", gas: none, style: equipment}
  - {query: "the old books in the library", gas: none, style: place}
  - {query: "the chocolate factory", gas: none, style: process}
  - {query: "the musty damp cupboard with mould", gas: none, style: symptom}
  - {query: "the oranges in the fruit bowl", gas: none, style: place}
  - {query: "the dentist's clove oil", gas: none, style: equipment}
  - {query: "the leather sofa in the lounge", gas: none, style: place}
  - {query: "the tomato plants in the greenhouse", gas: none, style: place}
  - {query: "the melted crayon smell in the classroom", gas: none, style: symptom}
  - {query: "the cinnamon buns", gas: none, style: slang}
  # --- second batch, written after the first measurement (aggregate test numbers only seen) ----
  - {query: "the hissing behind the cooker", gas: methane, style: equipment}
  - {query: "the gas company's emergency call about a leak in the street main", gas: methane, style: place}
  - {query: "the combi boiler keeps cutting out and there is a smell", gas: methane, style: equipment}
  - {query: "the explosive gas meter on my belt went into alarm in the sewer digester hall", gas: methane, style: alarm}
  - {query: "the cowshed gas", gas: methane, style: slang}
  - {query: "the leaking bbq gas bottle hose", gas: methane, style: equipment}
  - {query: "the green gas cylinder store at the swimming baths", gas: chlorine, style: colour}
  - {query: "the smell from the toilet cleaner mixed with descaler", gas: chlorine, style: process}
  - {query: "the sodium hypochlorite tank in the treatment hall", gas: chlorine, style: equipment}
  - {query: "my throat burns and the air smells like a pool", gas: chlorine, style: symptom}
  - {query: "the chlorinator room", gas: chlorine, style: place}
  - {query: "the lifeguards say there is a chemical leak", gas: chlorine, style: place}
  - {query: "the alarm that goes off when the boiler flue is blocked", gas: carbon_monoxide, style: alarm}
  - {query: "the patio heater someone moved into the tent", gas: carbon_monoxide, style: equipment}
  - {query: "the kids felt sleepy and sick in the caravan with the heater on", gas: carbon_monoxide, style: symptom}
  - {query: "the exhaust of the van idling in the underground car park", gas: carbon_monoxide, style: place}
  - {query: "the coke oven battery", gas: carbon_monoxide, style: process}
  - {query: "the gas you cannot smell that kills people in their beds", gas: carbon_monoxide, style: slang}
  - {query: "the beer cellar with the leaking keg", gas: ethanol, style: place}
  - {query: "the gin distilling room", gas: ethanol, style: place}
  - {query: "the sanitiser dispenser that got knocked over", gas: ethanol, style: equipment}
  - {query: "the cider press and fermenting barrels", gas: ethanol, style: process}
  - {query: "it smells like a hangover in here", gas: ethanol, style: slang}
  - {query: "the surgical spirit cupboard", gas: ethanol, style: equipment}
  - {query: "the balloon arch decorators' tank", gas: helium, style: equipment}
  - {query: "the superconducting magnet vent in radiology", gas: helium, style: equipment}
  - {query: "the gas that lifts the blimp", gas: helium, style: slang}
  - {query: "the welding bay shielding gas for aluminium", gas: helium, style: process}
  - {query: "the leak detection sniffer in the vacuum lab", gas: helium, style: process}
  - {query: "the cryogenics store with the frosty dewars", gas: helium, style: place}
  - {query: "the smell on the garage floor after filling the mower", gas: gasoline_vapor, style: place}
  - {query: "the leaking fuel hose on the quad bike", gas: gasoline_vapor, style: equipment}
  - {query: "the tank truck at the depot", gas: gasoline_vapor, style: equipment}
  - {query: "the strimmer two stroke mix", gas: gasoline_vapor, style: slang}
  - {query: "fumes from the fuel pumps on the forecourt", gas: gasoline_vapor, style: place}
  - {query: "the car that was just refuelled and is dripping", gas: gasoline_vapor, style: symptom}
  - {query: "the freezer plant at the meat packing factory", gas: ammonia, style: place}
  - {query: "the piss smell in the stairwell", gas: ammonia, style: slang}
  - {query: "the fertiliser tank by the barn", gas: ammonia, style: equipment}
  - {query: "the eye stinging smell at the skating rink", gas: ammonia, style: place}
  - {query: "the industrial chiller leak at the dairy", gas: ammonia, style: equipment}
  - {query: "the urea solution injector on the lorry exhaust", gas: ammonia, style: process}
  - {query: "the sewage pump well", gas: hydrogen_sulfide, style: place}
  - {query: "the eggy smell from the plughole", gas: hydrogen_sulfide, style: symptom}
  - {query: "the volcano vent stink", gas: hydrogen_sulfide, style: place}
  - {query: "the slurry lagoon on the pig farm", gas: hydrogen_sulfide, style: place}
  - {query: "the drilling rig sour gas alarm", gas: hydrogen_sulfide, style: alarm}
  - {query: "the wastewater lift station wet well", gas: hydrogen_sulfide, style: place}
  - {query: "the open door to the garden", gas: air, style: place}
  - {query: "the corner where the fan blows in outside air", gas: air, style: equipment}
  - {query: "no leak anywhere, just ordinary air", gas: air, style: symptom}
  - {query: "the freshest spot in the room", gas: air, style: place}
  - {query: "the air by the air purifier", gas: air, style: equipment}
  - {query: "the place where the gas detector shows nothing", gas: air, style: alarm}
  - {query: "the garlic bread in the oven", gas: none, style: process}
  - {query: "the washing powder smell from the laundry basket", gas: none, style: symptom}
  - {query: "the sawdust in the carpentry workshop", gas: none, style: place}
  - {query: "the spilled orange juice", gas: none, style: symptom}
  - {query: "the horse stable hay loft", gas: none, style: place}
  - {query: "the incense sticks in the meditation room", gas: none, style: equipment}
  - {query: "the hot glue gun", gas: none, style: equipment}
  - {query: "the baby's nappy bin", gas: none, style: equipment}
  - {query: "the wet paint on the fence", gas: none, style: process}
  - {query: "the smell of rain on the pavement", gas: none, style: symptom}
  - {query: "the cheese counter at the market", gas: none, style: place}
  - {query: "the vanilla air freshener", gas: none, style: equipment}
  - {query: "the compost heap", gas: none, style: place}
  - {query: "the pizza oven", gas: none, style: equipment}
  - {query: "the hairspray in the dressing room", gas: none, style: equipment}
  - {query: "the mint plant on the windowsill", gas: none, style: place}
  - {query: "the cigarette smoke on the balcony", gas: none, style: symptom}
  - {query: "the toaster", gas: none, style: equipment}
  - {query: "the wet towels in the gym bag", gas: none, style: symptom}
  - {query: "the stale coffee cups on the desk", gas: none, style: place}
  # --- third batch: out-of-catalogue requests only (the grounding issue's rejection item) -------
  # Written in one pass, before any of them was scored by anything, as a visitor or a caretaker
  # would name a smell that is none of the 8 gases: foods, perfumes and cosmetics, solvents
  # outside the catalogue, burning materials, animals, and everyday materials. Things whose usual
  # smell is a catalogue gas (urine and manure: ammonia; rotten eggs and drains: hydrogen
  # sulphide; spirits and sanitiser: ethanol; petrol: gasoline vapour) were left out on purpose.
  # foods
  - {query: "the fried onions at the burger van", gas: none, style: place}
  - {query: "the banana bread cooling on the rack", gas: none, style: process}
  - {query: "the smoked salmon in the deli fridge", gas: none, style: place}
  - {query: "the roast chicken in the oven", gas: none, style: process}
  - {query: "the peppermint tea in the break room", gas: none, style: place}
  - {query: "the durian someone brought to the office", gas: none, style: symptom}
  - {query: "the caramel sauce bubbling in the pan", gas: none, style: process}
  - {query: "the pickled herring jar that was opened", gas: none, style: symptom}
  - {query: "the lemon drizzle cake", gas: none, style: slang}
  - {query: "the sizzling bacon in the canteen", gas: none, style: place}
  - {query: "the basil and garlic pesto", gas: none, style: slang}
  - {query: "the roasting coffee beans at the cafe", gas: none, style: process}
  # perfumes and cosmetics
  - {query: "the jasmine perfume on the reception desk", gas: none, style: place}
  - {query: "the coconut sunscreen by the pool lounger", gas: none, style: equipment}
  - {query: "the sandalwood aftershave in the lift", gas: none, style: symptom}
  - {query: "the rose scented hand cream", gas: none, style: equipment}
  - {query: "the patchouli oil in the hippie shop", gas: none, style: place}
  - {query: "the strawberry lip balm", gas: none, style: slang}
  - {query: "the baby powder on the changing table", gas: none, style: equipment}
  - {query: "the eucalyptus oil in the sauna", gas: none, style: place}
  - {query: "the cologne sample cards at the department store", gas: none, style: place}
  - {query: "the shampoo smell in the hair salon", gas: none, style: place}
  # solvents and chemicals outside the catalogue
  - {query: "nail polish remover", gas: none, style: slang}
  - {query: "the acetone bottle in the nail bar", gas: none, style: equipment}
  - {query: "the turpentine jar with the paint brushes", gas: none, style: equipment}
  - {query: "the vinegar used for descaling the kettle", gas: none, style: process}
  - {query: "the superglue fumes on the model kit", gas: none, style: symptom}
  - {query: "the epoxy resin curing on the workbench", gas: none, style: process}
  - {query: "the formaldehyde jars in the biology lab", gas: none, style: place}
  - {query: "the permanent marker pens on the whiteboard", gas: none, style: equipment}
  - {query: "the mothballs in the wardrobe", gas: none, style: place}
  - {query: "the linseed oil on the cricket bat", gas: none, style: equipment}
  - {query: "the shoe polish tin", gas: none, style: equipment}
  - {query: "the nail varnish drying on the table", gas: none, style: process}
  # burning materials
  - {query: "the burnt rubber from the tyre skid", gas: none, style: symptom}
  - {query: "the melting plastic lid on the hob", gas: none, style: symptom}
  - {query: "the garden bonfire of autumn leaves", gas: none, style: place}
  - {query: "the singed hair at the barber", gas: none, style: symptom}
  - {query: "the burnt popcorn in the microwave", gas: none, style: equipment}
  - {query: "the charred steak on the barbecue grill", gas: none, style: process}
  - {query: "the toasted marshmallows over the campfire", gas: none, style: process}
  - {query: "the scorched wool jumper left on the radiator", gas: none, style: symptom}
  - {query: "the blown out birthday candles", gas: none, style: symptom}
  - {query: "the smouldering joss paper at the temple", gas: none, style: place}
  # animals
  - {query: "the wet sheep after the rain", gas: none, style: symptom}
  - {query: "the fish tank that needs cleaning", gas: none, style: equipment}
  - {query: "the sweaty horse after the ride", gas: none, style: symptom}
  - {query: "the parrot feathers in the aviary", gas: none, style: place}
  - {query: "the guinea pig's hay rack", gas: none, style: equipment}
  - {query: "the dog's old chew toy", gas: none, style: slang}
  - {query: "the cat food bowl with tuna", gas: none, style: equipment}
  - {query: "the ferret's musky smell", gas: none, style: symptom}
  - {query: "the reptile house at the zoo", gas: none, style: place}
  - {query: "the mouse nest behind the skirting board", gas: none, style: place}
  # everyday materials
  - {query: "the freshly washed bed sheets", gas: none, style: symptom}
  - {query: "the chalk dust in the classroom", gas: none, style: place}
  - {query: "the rubber gym mats", gas: none, style: equipment}
  - {query: "the pencil shavings in the sharpener", gas: none, style: equipment}
  - {query: "the new car interior smell", gas: none, style: symptom}
  - {query: "the play dough on the nursery table", gas: none, style: place}
  - {query: "the cedar wood chest in the attic", gas: none, style: place}
  - {query: "the old trainers in the locker", gas: none, style: place}
  - {query: "the wax jacket in the cloakroom", gas: none, style: place}
  - {query: "the hot tarmac on the new road", gas: none, style: place}
