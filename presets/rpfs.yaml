# Rubber-pad floating slab track (RPFS) on the 34.8 m box girder of the seed paper
# (Tables 2, 4 and 5). Every quantity is SI when written as a plain number; a string with
# a unit ("120 km/h", "50 um", "9.0e7 N/m") is converted. See docs/input-reference.md.
name: rpfs
description: Rubber-pad floating slab track on a 34.8 m simply supported box girder (paper Tables 2, 4, 5)
kind: floating-slab            # direct-fixation | floating-slab | sleeper

rail:                          # both rails merged
  bending-stiffness: 1.3247e7 N m^2
  mass: 120 kg/m
  loss-factor: 0.001

fastener:                      # one fastener = the pair of rail seats at one position
  type: WJ-7B
  stiffness: 9.0e7 N/m
  loss-factor: 0.2
  spacing: 0.58 m              # d_rp; fasteners are centred in their slab bay
  per-slab: 10                 # n_rp; n_s * n_rp * d_rp must equal the span
  clip-force: 18 kN            # minimum clip installation force per rail seat

slab:
  bending-stiffness: 2.34e8 N m^2
  mass: 2323.2 kg/m
  loss-factor: 0.05
  length: 5.8 m                # l_s, at most the bay n_rp * d_rp
  count: 6                     # n_s slabs per span

support:                       # rubber pads under each slab, centred about the slab centre
  stiffness: 1.74e8 N/m
  loss-factor: 0.25
  spacing: 1.45 m              # d_sp
  per-slab: 4                  # n_sp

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
    wavelength: 0.55238095 m   # L/63: the paper's 0.552 m snapped so that L/lambda is an integer

damping:
  model: hysteretic            # hysteretic (the paper's) | viscous
