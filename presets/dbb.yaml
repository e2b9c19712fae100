# Double-block ballastless track (DBB) on the 34.8 m box girder of the seed paper: the RPFS
# reduced by dropping the springs under the slab and merging the slab's bending stiffness and
# mass into the girder (paper section 2.2 and 5.1; reference-cases.md section 1).
name: dbb
description: Double-block ballastless track, slab merged into the 34.8 m girder (paper section 5.1)
kind: direct-fixation          # direct-fixation | floating-slab | sleeper

rail:                          # both rails merged
  bending-stiffness: 1.3247e7 N m^2
  mass: 120 kg/m
  loss-factor: 0.001

fastener:                      # one fastener = the pair of rail seats at one position
  type: WJ-7B
  stiffness: 9.0e7 N/m
  loss-factor: 0.2
  spacing: 0.58 m
  per-slab: 60                 # for direct fixation: fasteners per span, L / d_rp
  clip-force: 18 kN            # minimum clip installation force per rail seat

slab:                          # merged into the girder: EI added, mass smeared over the span
  bending-stiffness: 2.34e8 N m^2
  mass: 2323.2 kg/m
  loss-factor: 0.05
  length: 5.8 m
  count: 6                     # 6 x 5.8 m covers the whole span

girder:                        # simply supported on two bearings
  span: 34.8 m                 # L, the periodic cell
  bending-stiffness: 1.533e11 N m^2
  mass: 2.0163e4 kg/m
  loss-factor: 0.05
  bearing:
    stiffness: 1.0e13 N/m      # each of the two bearings
    loss-factor: 0.01
    offset: 0.65 m             # distance of each bearing from its girder end

train:
  preset: metro-a-4car         # 4 type-A metro cars, 16 wheels, 200 kN axle loads
  wheel-mass: 1350 kg          # unsprung mass per wheel position (both wheels of an axle)
  contact-stiffness: 2.8e9 N/m # linearised Hertz stiffness
  speed: 120 km/h

irregularity:                  # z = A cos(2 pi x / lambda), a crest at every girder's left end
  sine:
    amplitude: 50 um
    wavelength: 0.55238095 m   # L/63 (the paper: 0.552 m; L/lambda must be an integer)

damping:
  model: hysteretic            # hysteretic (the paper's) | viscous
