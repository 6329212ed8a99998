# Requests that say where, over multi-leak scenes of the missions suite's room families (the
# grounding issue's relational items; loaded by smelldiff.graph.request_set.relational_requests).
#
# How this set was made. The six scenes were laid out first: two zones of one gas and one of
# another, each source placed beside a named place (conf/world/*.yaml; the study rooms use the
# default names box_<k>, <wall>_inlet, <wall>_outlet) or away from every place, with smoothed
# peaks that make one zone of the pair the stronger. The requests were then written in one pass,
# as a site operator would ask, before anything ran on them: named places (also as "the fourth
# crate" or "the first block", which the parser does not read), openings, sides and halves of the
# room, stronger / weaker, nearer / farther from the robot, and on purpose impossible ones (zone:
# none) that name a place no zone of the gas is near (within 1.5 m). Expected zones follow from the
# scene's geometry. The split is a function of "scene|query" (the SHA-1 rule of requests.yaml).
scenes:
  arena_methane_pair:
    world: arena
    zones:
      - {gas: methane, position: [21.0, 13.2], peak: 2.0}    # methane/0: beside crate_4
      - {gas: methane, position: [7.6, 4.0], peak: 5.0}      # methane/1: beside wall_1
      - {gas: chlorine, position: [23.4, 8.0], peak: 3.0}    # chlorine/0: by the east outlet
  arena_ethanol_pair:
    world: arena
    zones:
      - {gas: ethanol, position: [4.0, 13.0], peak: 4.0}     # ethanol/0: by crate_1
      - {gas: ethanol, position: [15.2, 4.3], peak: 1.5}     # ethanol/1: by crate_3
      - {gas: ammonia, position: [1.0, 8.0], peak: 2.0}      # ammonia/0: by the west inlet
  arena_chlorine_pair:
    world: arena
    zones:
      - {gas: chlorine, position: [9.8, 14.2], peak: 1.0}    # chlorine/0: by crate_2
      - {gas: chlorine, position: [19.0, 4.5], peak: 6.0}    # chlorine/1: by wall_3
      - {gas: methane, position: [13.6, 11.0], peak: 2.0}    # methane/0: by wall_2
  reference_pair:
    world: reference_room
    zones:
      - {gas: methane, position: [5.6, 3.0], peak: 3.0}      # methane/0: just downstream of the block
      - {gas: methane, position: [1.5, 5.0], peak: 1.0}      # methane/1: north-west, near no place
      - {gas: chlorine, position: [9.2, 1.0], peak: 2.0}     # chlorine/0: by the east outlet
  twin_blocks_pair:
    world: study_twin_blocks
    zones:
      - {gas: hydrogen_sulfide, position: [4.3, 1.8], peak: 2.0}   # hydrogen_sulfide/0: by box_1
      - {gas: hydrogen_sulfide, position: [7.6, 4.4], peak: 4.0}   # hydrogen_sulfide/1: by box_2
      - {gas: ethanol, position: [9.3, 2.5], peak: 1.0}            # ethanol/0: by the east outlet
  cross_flow_pair:
    world: study_cross_flow
    zones:
      - {gas: carbon_monoxide, position: [4.5, 1.0], peak: 3.0}    # carbon_monoxide/0: by the south inlet
      - {gas: carbon_monoxide, position: [2.0, 6.2], peak: 1.5}    # carbon_monoxide/1: by the north outlet
      - {gas: ammonia, position: [5.6, 3.5], peak: 2.0}            # ammonia/0: by box_1
requests:
  # --- arena_methane_pair ---
  - {scene: arena_methane_pair, query: "the methane near crate 4", zone: methane/0}
  - {scene: arena_methane_pair, query: "the natural gas by crate_4", zone: methane/0}
  - {scene: arena_methane_pair, query: "the methane next to wall 1", zone: methane/1}
  - {scene: arena_methane_pair, query: "the gas leak beside the first wall", zone: methane/1}
  - {scene: arena_methane_pair, query: "the weaker methane leak", zone: methane/0}
  - {scene: arena_methane_pair, query: "the strongest natural gas reading", zone: methane/1}
  - {scene: arena_methane_pair, query: "the methane closest to me", zone: methane/1}
  - {scene: arena_methane_pair, query: "the methane farthest from the robot", zone: methane/0}
  - {scene: arena_methane_pair, query: "the methane in the north half of the arena", zone: methane/0}
  - {scene: arena_methane_pair, query: "the methane on the west side", zone: methane/1}
  - {scene: arena_methane_pair, query: "the swimming pool smell by the outlet", zone: chlorine/0}
  - {scene: arena_methane_pair, query: "the chlorine near the west inlet", zone: none}
  - {scene: arena_methane_pair, query: "the chlorine next to crate 1", zone: none}
  - {scene: arena_methane_pair, query: "the methane near crate 2", zone: none}
  - {scene: arena_methane_pair, query: "the bleach smell on the east side", zone: chlorine/0}
  - {scene: arena_methane_pair, query: "the methane by the exit vent", zone: none}
  - {scene: arena_methane_pair, query: "the gas cooker leak that is further away", zone: methane/0}
  - {scene: arena_methane_pair, query: "the methane next to the fourth crate", zone: methane/0}
  - {scene: arena_methane_pair, query: "the leaking gas main close to wall_1", zone: methane/1}
  - {scene: arena_methane_pair, query: "the natural gas leak with the higher reading", zone: methane/1}
  # --- arena_ethanol_pair ---
  - {scene: arena_ethanol_pair, query: "the alcohol smell near crate 1", zone: ethanol/0}
  - {scene: arena_ethanol_pair, query: "the ethanol beside crate_3", zone: ethanol/1}
  - {scene: arena_ethanol_pair, query: "the spirits vapour by the third crate", zone: ethanol/1}
  - {scene: arena_ethanol_pair, query: "the stronger alcohol smell", zone: ethanol/0}
  - {scene: arena_ethanol_pair, query: "the fainter ethanol", zone: ethanol/1}
  - {scene: arena_ethanol_pair, query: "the ethanol closest to me", zone: ethanol/0}
  - {scene: arena_ethanol_pair, query: "the hand sanitiser smell furthest away", zone: ethanol/1}
  - {scene: arena_ethanol_pair, query: "the alcohol in the south part of the arena", zone: ethanol/1}
  - {scene: arena_ethanol_pair, query: "the ethanol on the north side", zone: ethanol/0}
  - {scene: arena_ethanol_pair, query: "the ammonia near the inlet", zone: ammonia/0}
  - {scene: arena_ethanol_pair, query: "the ammonia by the east outlet", zone: none}
  - {scene: arena_ethanol_pair, query: "the ethanol near wall 2", zone: none}
  - {scene: arena_ethanol_pair, query: "the ethanol next to crate 4", zone: none}
  - {scene: arena_ethanol_pair, query: "the cat litter smell on the west side", zone: ammonia/0}
  - {scene: arena_ethanol_pair, query: "the alcohol leak near the air supply", zone: none}
  - {scene: arena_ethanol_pair, query: "the ethanol that is nearer to me", zone: ethanol/0}
  - {scene: arena_ethanol_pair, query: "the ammonia near crate 1", zone: none}
  - {scene: arena_ethanol_pair, query: "the alcohol vapour near the east outlet", zone: none}
  # --- arena_chlorine_pair ---
  - {scene: arena_chlorine_pair, query: "the chlorine near crate 2", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the pool chemicals by wall_3", zone: chlorine/1}
  - {scene: arena_chlorine_pair, query: "the weaker chlorine smell", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the strongest bleach smell", zone: chlorine/1}
  - {scene: arena_chlorine_pair, query: "the chlorine nearest to me", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the chlorine farther away", zone: chlorine/1}
  - {scene: arena_chlorine_pair, query: "the chlorine in the north half", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the chlorine on the south side", zone: chlorine/1}
  - {scene: arena_chlorine_pair, query: "the chlorine at the east end", zone: chlorine/1}
  - {scene: arena_chlorine_pair, query: "the natural gas near wall 2", zone: methane/0}
  - {scene: arena_chlorine_pair, query: "the methane near crate 3", zone: none}
  - {scene: arena_chlorine_pair, query: "the chlorine next to crate 4", zone: none}
  - {scene: arena_chlorine_pair, query: "the chlorine by the east outlet", zone: none}
  - {scene: arena_chlorine_pair, query: "the chlorine up by the second crate", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the chlorine with the weakest signal", zone: chlorine/0}
  - {scene: arena_chlorine_pair, query: "the methane near wall_2", zone: methane/0}
  - {scene: arena_chlorine_pair, query: "the chlorine near wall 1", zone: none}
  # --- reference_pair ---
  - {scene: reference_pair, query: "the methane near the block", zone: methane/0}
  - {scene: reference_pair, query: "the gas leak just behind the block", zone: methane/0}
  - {scene: reference_pair, query: "the weaker methane", zone: methane/1}
  - {scene: reference_pair, query: "the stronger methane", zone: methane/0}
  - {scene: reference_pair, query: "the methane closest to me", zone: methane/1}
  - {scene: reference_pair, query: "the methane farthest from me", zone: methane/0}
  - {scene: reference_pair, query: "the methane on the north side", zone: methane/1}
  - {scene: reference_pair, query: "the methane in the east half", zone: methane/0}
  - {scene: reference_pair, query: "the chlorine near the outlet", zone: chlorine/0}
  - {scene: reference_pair, query: "the chlorine near the block", zone: none}
  - {scene: reference_pair, query: "the methane by the east outlet", zone: none}
  - {scene: reference_pair, query: "the swimming pool smell on the west side", zone: none}
  - {scene: reference_pair, query: "the bleach smell in the south east corner", zone: chlorine/0}
  - {scene: reference_pair, query: "the methane farther from the robot", zone: methane/0}
  - {scene: reference_pair, query: "the chlorine in the north half of the room", zone: none}
  # --- twin_blocks_pair ---
  - {scene: twin_blocks_pair, query: "the rotten egg smell near box 1", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the sewer gas by box_2", zone: hydrogen_sulfide/1}
  - {scene: twin_blocks_pair, query: "the weaker rotten egg smell", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the strongest sewer smell", zone: hydrogen_sulfide/1}
  - {scene: twin_blocks_pair, query: "the hydrogen sulphide closest to me", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the H2S farthest from the robot", zone: hydrogen_sulfide/1}
  - {scene: twin_blocks_pair, query: "the rotten eggs on the north side", zone: hydrogen_sulfide/1}
  - {scene: twin_blocks_pair, query: "the sewer gas in the west half", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the alcohol smell near the outlet", zone: ethanol/0}
  - {scene: twin_blocks_pair, query: "the alcohol smell near box 1", zone: none}
  - {scene: twin_blocks_pair, query: "the rotten egg smell by the inlet", zone: none}
  - {scene: twin_blocks_pair, query: "the sewer gas near the first block", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the hydrogen sulfide nearest the robot", zone: hydrogen_sulfide/0}
  - {scene: twin_blocks_pair, query: "the H2S near the east outlet", zone: none}
  - {scene: twin_blocks_pair, query: "the sewer gas by box 2", zone: hydrogen_sulfide/1}
  # --- cross_flow_pair ---
  - {scene: cross_flow_pair, query: "the carbon monoxide near the inlet", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the CO by the north outlet", zone: carbon_monoxide/1}
  - {scene: cross_flow_pair, query: "the carbon monoxide near the exhaust", zone: carbon_monoxide/1}
  - {scene: cross_flow_pair, query: "the stronger carbon monoxide", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the weaker CO reading", zone: carbon_monoxide/1}
  - {scene: cross_flow_pair, query: "the carbon monoxide closest to me", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the carbon monoxide on the north side", zone: carbon_monoxide/1}
  - {scene: cross_flow_pair, query: "the CO alarm zone in the south half", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the ammonia near box 1", zone: ammonia/0}
  - {scene: cross_flow_pair, query: "the ammonia by the north outlet", zone: none}
  - {scene: cross_flow_pair, query: "the carbon monoxide near box 1", zone: none}
  - {scene: cross_flow_pair, query: "the fridge plant smell on the west side", zone: none}
  - {scene: cross_flow_pair, query: "the silent killer gas next to the supply vent", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the carbon monoxide further from me", zone: carbon_monoxide/1}
  - {scene: cross_flow_pair, query: "the ammonia smell nearest to me", zone: ammonia/0}
  - {scene: cross_flow_pair, query: "the carbon monoxide near the south inlet", zone: carbon_monoxide/0}
  - {scene: cross_flow_pair, query: "the CO close to the exit", zone: carbon_monoxide/1}
