# Shifted physics for every env where gravity or friction acts: each at 0.5x and 2x its default.
# Values are keyword arguments of gym.make (absolute, SI units), as in table2.yaml. Friction is
# one number where every geom's default is the same, else every colliding geom by name.
# Left out, because neither parameter can change their physics: ReacherXi-v0 and
# SwimmerXi-v0 (planar in a horizontal plane, no contacts), PusherXi-v0 (its default gravity is
# 0, which 0.5x and 2x leave at 0; friction is refused: frictionless contacts), and the
# dm_control reacher's dmc/ReacherEasyXi-v0 and
# dmc/ReacherHardXi-v0 (horizontal plane, contacts off), dmc/PointMassEasyXi-v0 (horizontal
# slides, contacts off), the fish (gravity and all constraints off) and the swimmers
# (dmc/SwimmerSwimmer6Xi-v0, dmc/SwimmerSwimmer15Xi-v0: horizontal plane, contacts off). The dm_control pendulum,
# cart-pole and acrobot have contacts off: gravity only; the finger has gravity off: friction only. Each target is registered as an id, like table2's:
# HopperXi-GravityHalf-v0, HopperXi-FrictionDouble-v0, dmc/CheetahRunXi-GravityHalf-v0, ...
name: shift
description: Gravity and friction at 0.5x and 2x their defaults, for every env where they act.
tasks:
  PendulumXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -5.0}
      gravity_double: {gravity: -20.0}
  InvertedPendulumXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  InvertedDoublePendulumXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  HalfCheetahXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.2}
      friction_double: {friction: 0.8}
  HopperXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, torso_geom: 0.45, thigh_geom: 0.45, leg_geom: 0.45, foot_geom: 1.0}}
      friction_double: {friction: {floor: 2.0, torso_geom: 1.8, thigh_geom: 1.8, leg_geom: 1.8, foot_geom: 4.0}}
  Walker2dXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.35, torso_geom: 0.45, thigh_geom: 0.45, leg_geom: 0.45, foot_geom: 0.95, thigh_left_geom: 0.45, leg_left_geom: 0.45, foot_left_geom: 0.95}}
      friction_double: {friction: {floor: 1.4, torso_geom: 1.8, thigh_geom: 1.8, leg_geom: 1.8, foot_geom: 3.8, thigh_left_geom: 1.8, leg_left_geom: 1.8, foot_left_geom: 3.8}}
  AntXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  HumanoidXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  HumanoidStandupXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/PendulumSwingupXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/CartpoleBalanceXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/CartpoleSwingupXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/AcrobotSwingupXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/CheetahRunXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {ground: 0.5, torso: 0.2, head: 0.2, bthigh: 0.2, bshin: 0.2, bfoot: 0.2, fthigh: 0.2, fshin: 0.2, ffoot: 0.2}}
      friction_double: {friction: {ground: 2.0, torso: 0.8, head: 0.8, bthigh: 0.8, bshin: 0.8, bfoot: 0.8, fthigh: 0.8, fshin: 0.8, ffoot: 0.8}}
  dmc/WalkerWalkXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.35}
      friction_double: {friction: 1.4}
  dmc/HopperHopXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/AcrobotSwingupSparseXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/CartpoleBalanceSparseXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/CartpoleSwingupSparseXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
  dmc/HopperStandXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/WalkerStandXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.35}
      friction_double: {friction: 1.4}
  dmc/WalkerRunXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.35}
      friction_double: {friction: 1.4}
  dmc/BallInCupCatchXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/HumanoidStandXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, torso: 0.35, upper_waist: 0.35, head: 0.35, lower_waist: 0.35, butt: 0.35, right_thigh: 0.35, right_shin: 0.35, right_right_foot: 0.35, left_right_foot: 0.35, left_thigh: 0.35, left_shin: 0.35, left_left_foot: 0.35, right_left_foot: 0.35, right_upper_arm: 0.35, right_lower_arm: 0.35, right_hand: 0.35, left_upper_arm: 0.35, left_lower_arm: 0.35, left_hand: 0.35}}
      friction_double: {friction: {floor: 2.0, torso: 1.4, upper_waist: 1.4, head: 1.4, lower_waist: 1.4, butt: 1.4, right_thigh: 1.4, right_shin: 1.4, right_right_foot: 1.4, left_right_foot: 1.4, left_thigh: 1.4, left_shin: 1.4, left_left_foot: 1.4, right_left_foot: 1.4, right_upper_arm: 1.4, right_lower_arm: 1.4, right_hand: 1.4, left_upper_arm: 1.4, left_lower_arm: 1.4, left_hand: 1.4}}
  dmc/HumanoidWalkXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, torso: 0.35, upper_waist: 0.35, head: 0.35, lower_waist: 0.35, butt: 0.35, right_thigh: 0.35, right_shin: 0.35, right_right_foot: 0.35, left_right_foot: 0.35, left_thigh: 0.35, left_shin: 0.35, left_left_foot: 0.35, right_left_foot: 0.35, right_upper_arm: 0.35, right_lower_arm: 0.35, right_hand: 0.35, left_upper_arm: 0.35, left_lower_arm: 0.35, left_hand: 0.35}}
      friction_double: {friction: {floor: 2.0, torso: 1.4, upper_waist: 1.4, head: 1.4, lower_waist: 1.4, butt: 1.4, right_thigh: 1.4, right_shin: 1.4, right_right_foot: 1.4, left_right_foot: 1.4, left_thigh: 1.4, left_shin: 1.4, left_left_foot: 1.4, right_left_foot: 1.4, right_upper_arm: 1.4, right_lower_arm: 1.4, right_hand: 1.4, left_upper_arm: 1.4, left_lower_arm: 1.4, left_hand: 1.4}}
  dmc/HumanoidRunXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, torso: 0.35, upper_waist: 0.35, head: 0.35, lower_waist: 0.35, butt: 0.35, right_thigh: 0.35, right_shin: 0.35, right_right_foot: 0.35, left_right_foot: 0.35, left_thigh: 0.35, left_shin: 0.35, left_left_foot: 0.35, right_left_foot: 0.35, right_upper_arm: 0.35, right_lower_arm: 0.35, right_hand: 0.35, left_upper_arm: 0.35, left_lower_arm: 0.35, left_hand: 0.35}}
      friction_double: {friction: {floor: 2.0, torso: 1.4, upper_waist: 1.4, head: 1.4, lower_waist: 1.4, butt: 1.4, right_thigh: 1.4, right_shin: 1.4, right_right_foot: 1.4, left_right_foot: 1.4, left_thigh: 1.4, left_shin: 1.4, left_left_foot: 1.4, right_left_foot: 1.4, right_upper_arm: 1.4, right_lower_arm: 1.4, right_hand: 1.4, left_upper_arm: 1.4, left_lower_arm: 1.4, left_hand: 1.4}}
  dmc/FingerSpinXi-v0:
    source: {}
    targets:
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/FingerTurnEasyXi-v0:
    source: {}
    targets:
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/FingerTurnHardXi-v0:
    source: {}
    targets:
      friction_half: {friction: 0.5}
      friction_double: {friction: 2.0}
  dmc/ManipulatorBringBallXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: 0.35}
      friction_double: {friction: 1.4}
  dmc/QuadrupedWalkXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, eye_r: 0.5, eye_l: 0.5, torso: 0.5, thigh_front_left: 0.5, shin_front_left: 0.5, foot_front_left: 0.5, toe_front_left: 0.75, thigh_front_right: 0.5, shin_front_right: 0.5, foot_front_right: 0.5, toe_front_right: 0.75, thigh_back_right: 0.5, shin_back_right: 0.5, foot_back_right: 0.5, toe_back_right: 0.75, thigh_back_left: 0.5, shin_back_left: 0.5, foot_back_left: 0.5, toe_back_left: 0.75}}
      friction_double: {friction: {floor: 2.0, eye_r: 2.0, eye_l: 2.0, torso: 2.0, thigh_front_left: 2.0, shin_front_left: 2.0, foot_front_left: 2.0, toe_front_left: 3.0, thigh_front_right: 2.0, shin_front_right: 2.0, foot_front_right: 2.0, toe_front_right: 3.0, thigh_back_right: 2.0, shin_back_right: 2.0, foot_back_right: 2.0, toe_back_right: 3.0, thigh_back_left: 2.0, shin_back_left: 2.0, foot_back_left: 2.0, toe_back_left: 3.0}}
  dmc/QuadrupedRunXi-v0:
    source: {}
    targets:
      gravity_half: {gravity: -4.905}
      gravity_double: {gravity: -19.62}
      friction_half: {friction: {floor: 0.5, eye_r: 0.5, eye_l: 0.5, torso: 0.5, thigh_front_left: 0.5, shin_front_left: 0.5, foot_front_left: 0.5, toe_front_left: 0.75, thigh_front_right: 0.5, shin_front_right: 0.5, foot_front_right: 0.5, toe_front_right: 0.75, thigh_back_right: 0.5, shin_back_right: 0.5, foot_back_right: 0.5, toe_back_right: 0.75, thigh_back_left: 0.5, shin_back_left: 0.5, foot_back_left: 0.5, toe_back_left: 0.75}}
      friction_double: {friction: {floor: 2.0, eye_r: 2.0, eye_l: 2.0, torso: 2.0, thigh_front_left: 2.0, shin_front_left: 2.0, foot_front_left: 2.0, toe_front_left: 3.0, thigh_front_right: 2.0, shin_front_right: 2.0, foot_front_right: 2.0, toe_front_right: 3.0, thigh_back_right: 2.0, shin_back_right: 2.0, foot_back_right: 2.0, toe_back_right: 3.0, thigh_back_left: 2.0, shin_back_left: 2.0, foot_back_left: 2.0, toe_back_left: 3.0}}
