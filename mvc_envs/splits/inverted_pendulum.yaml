# Mass and length of the cart-pole, as factors of their defaults; the grid moves gravity and damping, Table 2's parameters.
task: InvertedPendulumXi-v0
reference: "Packer et al. 2018, Assessing Generalization in Deep Reinforcement Learning, Table 1's pendulum factors [0.75, 1.25] (Random) and [0.5, 1.5] (Extreme), applied to the pole's mass and length"
space:
  mass: {low: 0.25, high: 4, log: true, relative: true}   # x every body's mass
  length: {low: 0.5, high: 2, log: true, relative: true}   # x every pole's length
  gravity: {low: 0.5, high: 2, log: true, relative: true}   # x 9.81 m/s^2
  damping: {low: 0.25, high: 4, log: true, relative: true}   # x every joint's damping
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
    test: {grid: {gravity: 9, damping: 9}}
