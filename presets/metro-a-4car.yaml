# Train preset: 4 Chinese type-A metro cars (the seed paper's Figure 5 is lost; this geometry
# is the presets' assumption, reference-cases.md section 2.1). Wheels behind the leading one
# are at 22.8 i + {0, 2.5, 15.7, 18.2} m, i = 0..3; 16 wheel positions with 200 kN axle loads.
# Use it from a design with `train: { preset: metro-a-4car }`.
train-preset: metro-a-4car
description: 4 type-A metro cars, 16 axles of 200 kN, car 22.8 m, bogie centres 15.7 m, wheelbase 2.5 m
consist:
  cars: 4
  car-length: 22.8 m           # leading axle of one car to the leading axle of the next
  bogie-spacing: 15.7 m        # bogie centre distance
  wheelbase: 2.5 m             # axle distance within a bogie
  axle-load: 200 kN
