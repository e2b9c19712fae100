# Verification case of Sheng et al. (2007) as in the seed paper's Table 1: a single wheel on a
# smooth rail over equally spaced rigid sleepers on ballast springs on rigid ground. The cell
# is one sleeper bay; the sleeper is a short, practically rigid slab with one fastener above
# and one ballast spring at its centre. Expect a wheel/rail force periodic at c/d = 66.7 Hz
# about the 100 kN mean with a swing of well under 1 kN.
name: sheng2007-ballasted
description: Sheng et al. 2007 ballasted track, one wheel on a smooth rail over rigid sleepers on rigid ground (Table 1)
kind: sleeper

rail:
  bending-stiffness: 6.42e6 N m^2
  mass: 120.73 kg/m
  loss-factor: 0.01

fastener:                      # rail pads
  type: rail pad
  stiffness: 3.50e8 N/m
  loss-factor: 0.25
  spacing: 0.6 m
  per-slab: 1

slab:                          # the sleeper
  bending-stiffness: 1.0e9 N m^2   # practically rigid
  mass: 648 kg/m
  loss-factor: 0.0
  length: 0.25 m
  count: 1

support:                       # ballast
  stiffness: 5.0e7 N/m
  loss-factor: 1.0
  spacing: 0.6 m
  per-slab: 1

ground: rigid
cell-length: 0.6 m             # one sleeper bay

train:
  wheels:
    - offset: 0 m
      load: 100 kN
  wheel-mass: 1350 kg
  contact-stiffness: 1.40e9 N/m
  speed: 40 m/s

damping:
  model: hysteretic
