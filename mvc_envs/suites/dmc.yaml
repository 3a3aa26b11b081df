# The dm_control suite's tasks with Hard / Harder targets in the spirit of Table 2: Hard changes one
# physical property a little, Harder changes it more and adds a second one. Where a task has a
# counterpart in Table 2, the same change (pendulum: mass, then mass and length; reacher: the second
# link's density, then also its joint's damping; cheetah: gravity, then gravity and the back leg's
# damping); elsewhere gravity, then gravity and damping. Values are keyword arguments of gym.make
# (absolute, SI units); each domain's class docstring in mvc_envs/dmc.py says what they mean.
name: dmc
description: dm_control suite tasks with Hard / Harder targets in the spirit of Table 2.
tasks:
  dmc/PendulumSwingupXi-v0:
    source: {}
    targets:
      hard: {mass: 2.0}                     # the bob, 1 -> 2 kg
      harder: {mass: 2.0, length: 1.0}      # and the pole, 0.5 -> 1 m
  dmc/CartpoleBalanceXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      # The defaults (slider 5e-4, hinge 2e-6) are near zero: doubling them would change nothing.
      harder: {gravity: -20.0, damping: {slider: 0.5, hinge_1: 0.01}}
  dmc/CartpoleSwingupXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {slider: 0.5, hinge_1: 0.01}}
  dmc/AcrobotSwingupXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 0.1}                  # both joints, 0.05 -> 0.1
  dmc/ReacherEasyXi-v0:
    source: {}
    targets:
      hard: {density: {hand: 2000.0}}                         # the second link, 1000 -> 2000
      harder: {density: {hand: 2000.0}, damping: {wrist: 0.02}}   # and its joint, 0.01 -> 0.02
  dmc/ReacherHardXi-v0:
    source: {}
    targets:
      hard: {density: {hand: 2000.0}}
      harder: {density: {hand: 2000.0}, damping: {wrist: 0.02}}
  dmc/CheetahRunXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {bthigh: 12.0, bshin: 9.0, bfoot: 6.0}}
  dmc/WalkerWalkXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip: 0.2, right_knee: 0.2, right_ankle: 0.2}}
  dmc/HopperHopXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 0.1}                  # the four leg joints, 0.05 -> 0.1
  # The domains' other BENCHMARKING tasks: the same targets as their siblings above.
  dmc/AcrobotSwingupSparseXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 0.1}
  dmc/CartpoleBalanceSparseXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {slider: 0.5, hinge_1: 0.01}}
  dmc/CartpoleSwingupSparseXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {slider: 0.5, hinge_1: 0.01}}
  dmc/HopperStandXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 0.1}
  dmc/WalkerStandXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip: 0.2, right_knee: 0.2, right_ankle: 0.2}}
  dmc/WalkerRunXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip: 0.2, right_knee: 0.2, right_ankle: 0.2}}
  dmc/PointMassEasyXi-v0:
    source: {}
    targets:
      hard: {mass: 0.6}
      harder: {mass: 0.6, damping: 2.0}
  dmc/BallInCupCatchXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, mass: {ball: 0.13089969389957473}}
  dmc/FishUprightXi-v0:
    source: {}
    targets:
      hard: {medium_density: 2500.0}
      harder: {medium_density: 1250.0}
  dmc/FishSwimXi-v0:
    source: {}
    targets:
      hard: {medium_density: 2500.0}
      harder: {medium_density: 1250.0}
  dmc/HumanoidStandXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip_x: 10.0, right_hip_z: 10.0, right_hip_y: 10.0, right_knee: 0.4, right_ankle_y: 0.4, right_ankle_x: 0.4}}
  dmc/HumanoidWalkXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip_x: 10.0, right_hip_z: 10.0, right_hip_y: 10.0, right_knee: 0.4, right_ankle_y: 0.4, right_ankle_x: 0.4}}
  dmc/HumanoidRunXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {right_hip_x: 10.0, right_hip_z: 10.0, right_hip_y: 10.0, right_knee: 0.4, right_ankle_y: 0.4, right_ankle_x: 0.4}}
  dmc/FingerSpinXi-v0:
    source: {}
    targets:
      hard: {mass: {spinner: 4.917639700419223}}
      harder: {mass: {spinner: 4.917639700419223}, damping: {hinge: 1.0}}
  dmc/FingerTurnEasyXi-v0:
    source: {}
    targets:
      hard: {mass: {spinner: 4.917639700419223}}
      harder: {mass: {spinner: 4.917639700419223}, damping: {hinge: 1.0}}
  dmc/FingerTurnHardXi-v0:
    source: {}
    targets:
      hard: {mass: {spinner: 4.917639700419223}}
      harder: {mass: {spinner: 4.917639700419223}, damping: {hinge: 1.0}}
  dmc/SwimmerSwimmer6Xi-v0:
    source: {}
    targets:
      hard: {medium_density: 1500.0}                # the fluid, 3000 -> 1500 kg/m^3
      harder: {medium_density: 1500.0, mass: 0.12}  # and every link, 0.01 -> 0.02 kg
  dmc/SwimmerSwimmer15Xi-v0:
    source: {}
    targets:
      hard: {medium_density: 1500.0}
      harder: {medium_density: 1500.0, mass: 0.3}
  dmc/ManipulatorBringBallXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, mass: {ball: 0.08920447620113095}}  # the ball's mass doubled
  dmc/QuadrupedWalkXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {yaw_front_left: 60.0, pitch_front_left: 60.0, knee_front_left: 60.0, ankle_front_left: 60.0}}
  dmc/QuadrupedRunXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {yaw_front_left: 60.0, pitch_front_left: 60.0, knee_front_left: 60.0, ankle_front_left: 60.0}}
