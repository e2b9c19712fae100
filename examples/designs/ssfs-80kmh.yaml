# The steel-spring floating slab track at 80 km/h with a viscous damping model whose girder
# reference frequency is given explicitly.
extends: ssfs
description: SSFS at 80 km/h, viscous damping
train:
  speed: 80 km/h
damping:
  model: viscous
  reference-frequencies:
    girder: 3.6 Hz
