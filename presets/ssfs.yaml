# Steel-spring floating slab track (SSFS) on the 34.8 m box girder of the seed paper
# (Tables 3, 4 and 5). Table 3's 7 slabs of 5.0 m make 35.0 m, not the 34.8 m span; the
# bridge is the same for all three tracks, so the slab length is 34.8/7 m and the fastener
# and spring spacings are l_s/8 and l_s/4 (reference-cases.md section 2.3).
name: ssfs
description: Steel-spring floating slab track on a 34.8 m simply supported box girder (paper Tables 3, 4, 5)
kind: floating-slab            # direct-fixation | floating-slab | sleeper

rail:                          # both rails merged
  bending-stiffness: 1.3453e7 N m^2
  mass: 121.28 kg/m
  loss-factor: 0.001

fastener:                      # one fastener = the pair of rail seats at one position
  type: DTV-I2
  stiffness: 8.7e7 N/m
  loss-factor: 0.2
  spacing: 0.62142857 m        # l_s / 8 (Table 3: 0.625 m)
  per-slab: 8                  # n_rp; n_s * n_rp * d_rp must equal the span
  clip-force: 16.5 kN          # minimum clip installation force per rail seat

slab:
  bending-stiffness: 2.39e8 N m^2
  mass: 3085.3 kg/m
  loss-factor: 0.05
  length: 4.9714286 m          # 34.8 / 7 (Table 3: 5.0 m)
  count: 7                     # n_s slabs per span

support:                       # steel springs
  stiffness: 3.0e7 N/m
  loss-factor: 0.25
  spacing: 1.2428571 m         # l_s / 4 (Table 3: 1.25 m)
  per-slab: 4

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
