# Value learning ablation (docs/RESULTS.md, "Ablations"): the PendulumXi-v0 bench's MVC settings
# with value TD on the current transition only (the paper's Eq. 5) instead of replay minibatches.
mvc:
  preset: pendulum-short
  value_td: online
