# The generated storage hall (50 m x 25 m, 8 m high) explored by ground robots up to 2.5 m:
# their cameras, 0.45 m above the floor with 58.5 degrees vertically and 5 m of range, never
# see the upper part of the generator's 8 m box.
world: storage
seed: 1
explore_box: {min: [0, 0, 0], max: [50, 25, 2.5]}
