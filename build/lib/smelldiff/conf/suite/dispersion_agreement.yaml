# Mean-field vs filament time averages (peak position and profile correlation at z = 0.5 m).
_target_: smelldiff.eval.dispersion_agreement.DispersionAgreementSuite
world: reference_room
speed: 0.5                # m/s inlet (dt 0.1 s satisfies the CFL-like rule up to 0.8 m/s)
gases: [ethanol, methane, chlorine]
sources:
  - [2.0, 2.55, 0.5]
  - [6.5, 1.2, 0.5]
  - [3.0, 4.6, 0.5]
seed: ${seed}
