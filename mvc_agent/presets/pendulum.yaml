# PendulumXi-v0 and its variants (`mvc train PendulumXi-v0` picks it): the `pendulum-short`
# preset unchanged. Its 8000-step bench ended at -85.2, -167.4 and -108.5 (seeds 0-2, 5
# evaluation episodes; docs/RESULTS.md, Table 3). Normalisation, random warm-up and models
# trained every step were measured on top of it and not kept: 10000 steps, 10 evaluation
# episodes, -211.4 and -313.2 (normalise + 1000 random steps, seeds 0-1), -188.6 (the same with
# models trained every step, seed 0; 3x slower). The diagnosis puts the pendulum's failures in
# the value, not in the model or the planner (docs/RESULTS.md, "Making MVC learn").
base: pendulum-short
