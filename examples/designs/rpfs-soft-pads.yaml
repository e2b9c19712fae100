# A variant of the rubber-pad floating slab track with softer slab pads: everything else is
# inherited from the `rpfs` preset (trackcheck presets rpfs).
extends: rpfs
name: rpfs-soft-pads
description: RPFS with slab pads of 1.2e8 N/m instead of 1.74e8 N/m
support:
  stiffness: 120 kN/mm
