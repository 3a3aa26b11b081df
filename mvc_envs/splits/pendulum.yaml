# The pendulum's mass and length, with Packer et al.'s Random and Extreme ranges; the grid spans Table 2's targets (mass 2, length 2).
task: PendulumXi-v0
reference: "Packer et al. 2018, Assessing Generalization in Deep Reinforcement Learning, Table 1 (Pendulum: length and mass, Random [0.75, 1.25], Extreme [0.5, 0.75] U [1.25, 1.5])"
space:
  mass: {low: 0.5, high: 2.5, default: 1.0}   # kg, the bob
  length: {low: 0.5, high: 2.5, default: 1.0}   # m, the rod
splits:
  iid:                 # train on the Random range, test on 50 draws of it
    train: {uniform: {mass: [0.75, 1.25], length: [0.75, 1.25]}}
    test: {draws: 50, seed: 0}
  interpolation:       # train on a 5 x 5 grid of the Random range, test on its 4 x 4 cell centres
    train: {grid: {mass: [0.75, 1.25, 5], length: [0.75, 1.25, 5]}}
    test: {grid: {mass: [0.8125, 1.1875, 4], length: [0.8125, 1.1875, 4]}}
  extrapolation:       # Packer et al.'s Random -> Extreme: test where some axis leaves the Random range
    train: {uniform: {mass: [0.75, 1.25], length: [0.75, 1.25]}}
    test: {grid: {mass: [0.5, 1.5, 6], length: [0.5, 1.5, 6]},
           outside: {mass: [0.75, 1.25], length: [0.75, 1.25]}}
  combinatorial:       # train on one axis at a time over the Extreme range, test on joint changes
    train: {one_factor: {mass: [0.5, 1.5, 5], length: [0.5, 1.5, 5]}}
    test: {grid: {mass: [0.5, 1.5, 5], length: [0.5, 1.5, 5]}, min_changed: 2}
  grid:                # a 9 x 9 grid over the whole space of two axes, training at default physics
    test: {grid: {mass: 9, length: 9}}
