# Table 2 of "Transfer Value or Policy? A Value-centric Framework Towards Transferrable Continuous
# Reinforcement Learning": each task's source env and its Hard / Harder targets. Values are
# keyword arguments of gym.make (absolute, SI units); see each env's docstring for their meaning.
name: table2
description: The paper's Hard / Harder transfer suite (Table 2).
tasks:
  PendulumXi-v0:
    source: {}
    targets:
      hard: {mass: 2.0}
      harder: {mass: 2.0, length: 2.0}
  ReacherXi-v0:
    source: {}
    targets:
      hard: {density: {body1: 2000.0}}
      harder: {density: {body1: 2000.0}, damping: {joint1: 2.0}}
  InvertedPendulumXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 2.0}
  InvertedDoublePendulumXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: 0.1}
  HalfCheetahXi-v0:
    source: {}
    targets:
      hard: {gravity: -15.0}
      harder: {gravity: -20.0, damping: {bthigh: 12.0, bshin: 9.0, bfoot: 6.0}}
