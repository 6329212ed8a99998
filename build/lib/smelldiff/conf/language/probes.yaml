# Gas-free reference probes for Nearest Neighbor Normalization (paper: 12 probes, k = 12,
# alpha = 1): requests that name no gas, no smell source and no place typical of one.
reference_probes:
  - "where is it"
  - "go there"
  - "find the smell"
  - "take me to the source"
  - "something smells strange"
  - "check this area"
  - "navigate to the zone"
  - "is there anything here"
  - "what is that odour"
  - "follow the scent"
  - "locate the problem"
  - "show me the leak"
# The no-gas candidate.
air:
  name: air
  description: "Clean, fresh air with no gas and no smell: an ordinary ventilated room."
