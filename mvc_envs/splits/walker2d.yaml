# Density and friction with Packer et al.'s Random and Extreme ranges; the grid moves gravity and damping (a 9 x 9 log grid, the default at its centre).
task: Walker2dXi-v0
reference: "Packer et al. 2018, Assessing Generalization in Deep Reinforcement Learning, Table 1 (HalfCheetah and Hopper: density Random [750, 1250], Extreme [500, 750] U [1250, 1500] kg/m^3 of a default 1000; friction Random [0.5, 1.1], Extreme [0.2, 0.5] U [1.1, 1.4] of Roboschool's default 0.8, both here as factors of the default)"
space:
  density: {low: 0.5, high: 1.5, log: false, relative: true}   # x every body's density
  friction: {low: 0.25, high: 1.75, log: false, relative: true}   # x every geom's sliding friction
  gravity: {low: 0.5, high: 2, log: true, relative: true}   # x 9.81 m/s^2
  damping: {low: 0.25, high: 4, log: true, relative: true}   # x every robot joint's damping
splits:
  iid:                 # train on the Random range, test on 50 draws of it
    train: {uniform: {density: [0.75, 1.25], friction: [0.625, 1.375]}}
    test: {draws: 50, seed: 0}
  interpolation:       # train on a 5 x 5 grid of the Random range, test on its 4 x 4 cell centres
    train: {grid: {density: [0.75, 1.25, 5], friction: [0.625, 1.375, 5]}}
    test: {grid: {density: [0.8125, 1.1875, 4], friction: [0.71875, 1.28125, 4]}}
  extrapolation:       # Packer et al.'s Random -> Extreme: test where some axis leaves the Random range
    train: {uniform: {density: [0.75, 1.25], friction: [0.625, 1.375]}}
    test: {grid: {density: [0.5, 1.5, 6], friction: [0.25, 1.75, 6]},
           outside: {density: [0.75, 1.25], friction: [0.625, 1.375]}}
  combinatorial:       # train on one axis at a time over the Extreme range, test on joint changes
    train: {one_factor: {density: [0.5, 1.5, 5], friction: [0.25, 1.75, 5]}}
    test: {grid: {density: [0.5, 1.5, 5], friction: [0.25, 1.75, 5]}, min_changed: 2}
  grid:                # a 9 x 9 grid over the whole space of two axes, training at default physics
    test: {grid: {gravity: 9, damping: 9}}
