"""Locate a trained MVC agent's failure: model, value or planner (`mvc_agent.diagnosis`).

    python benchmarks/diagnose.py RUN [--episodes 3] [--states 50] [--candidates 64] [--json F]

RUN is a checkpoint directory (`mvc train --out RUN`, or a phase's `model/` in a bench). The env
is the registered id the checkpoint last trained on; `--xi JSON` adds physics keywords, and the
script says so when the env's resolved physics differ from the checkpoint's. Prints:

- model: f_T's one-step RMSE per state dimension over the std of that dimension's true change
  (1.0 = no better than the mean change), f_R's likewise, f_D's accuracy;
- value: f_V against discounted Monte Carlo returns of greedy episodes (bias, RMSE, RMSE over
  the returns' std, correlation; `tail` = weight of the f_V completion of truncated episodes);
- planner: at evenly spread visited states, the planner's action against `--candidates` random
  ones scored on the true simulator (MuJoCo state restored) by r + gamma f_V(s'): regret, regret
  over the candidates' spread, share of candidates that beat it, optimism = the model's
  objective minus the true score of its choice, the search gap, and with an ensemble f_T the
  members' disagreement u at the choice and at the random candidates.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import torch

import mvc_envs  # noqa: F401  (registers the ids)
from mvc_agent.checkpoint import load_checkpoint
from mvc_agent.diagnosis import diagnose


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--states", type=int, default=50)
    parser.add_argument("--candidates", type=int, default=64)
    parser.add_argument("--json", default=None)
    parser.add_argument("--xi", default="{}", help="physics keywords for gym.make, as JSON")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    agent, run, _ = load_checkpoint(args.run, load_replay=False)
    env = gym.make(run.env_id, **json.loads(args.xi), **run.env_kwargs)
    if run.xi and getattr(env.unwrapped, "xi", run.xi) != run.xi:
        print(f"note: the checkpoint trained on physics {run.xi}; this env has "
              f"{env.unwrapped.xi} (pass --xi)")
    out = diagnose(agent, env, args.episodes, args.states, args.candidates)
    m, v, p = out["model"], out["value"], out["planner"]
    print(f"{args.run}: {run.env_id} {run.xi or ''}, phase {agent.phase}, {agent.total_steps} steps, "
          f"k = {agent.k}, gate {'on' if agent.gate else 'off'}")
    print(f"greedy returns: {', '.join(f'{r:.1f}' for r in out['returns'])}")
    f_d = ("unused (no termination seen)" if m["termination_accuracy"] is None
           else f"accuracy {m['termination_accuracy']:.3f}")
    per_dim = ", ".join("const" if e is None else f"{e:.2f}" for e in m["transition_nrmse"])
    constant = "".join(f"; dimension {i} never changes, RMSE {e:.2g}"
                       for i, e in m["transition_constant_rmse"].items())
    mean = "n/a" if m["transition_nrmse_mean"] is None else f"{m['transition_nrmse_mean']:.3f}"
    print(f"model ({m['transitions']} held-out transitions): f_T nRMSE mean {mean} [{per_dim}]"
          f"{constant}; f_R nRMSE {m['reward_nrmse']:.3f}; f_D {f_d} ({m['terminations']} terminations)")
    print(f"value ({v['states']} states): mean return {v['mean_return']:.1f}, bias {v['bias']:+.1f}, "
          f"RMSE {v['rmse']:.1f} ({v['relative_rmse']:.2f} of the returns' std), "
          f"correlation {v['correlation']:.3f}, tail {v['tail']:.2f}")
    print(f"planner ({p['states']} states x {p['candidates']} candidates): regret {p['regret']:.3f} "
          f"({p['regret_over_spread']:.2f} of the spread), beaten by {100 * p['share_beaten']:.1f} % "
          f"of candidates, optimism {p['optimism']:+.2f}, search gap {p['search_gap']:+.3f}")
    if "disagreement_chosen" in p:
        print(f"ensemble of {len(agent.nets.transition_names)}: disagreement u "
              f"{p['disagreement_chosen']:.4f} at the choice, {p['disagreement_random']:.4f} at "
              f"random candidates")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
