"""Networks with a known planning objective, for the planner's and the ensemble's tests (a
helper module of the tests, not a test file)."""

from __future__ import annotations

import torch

from mvc_agent.config import MVCConfig
from mvc_agent.networks import MVCNetworks, linear_layers


def tent_networks(**fields) -> MVCNetworks:
    """Networks whose objective is f_R alone: two tents in a, heights 1 at -0.6 and 2 at 0.5.

    f_R(a) = relu(1 - 5|a + 0.6|) + 2 relu(1 - 10|a - 0.5|), exact with ReLU layers:
    |x| = relu(x) + relu(-x), then a second layer takes relu(1 - 5 * |.|). `fields` are more
    config fields (an ensemble's, say); every network but f_R is 0.
    """
    config = MVCConfig(transition_hidden=[4], reward_hidden=[4, 2], termination_hidden=[4],
                       value_hidden=[4], **fields)
    nets = MVCNetworks(1, 1, config)
    with torch.no_grad():
        for p in nets.parameters():
            p.zero_()  # f_T = 0 and f_V = 0: J(s, a) = f_R(s, a)
        first, second, out = linear_layers(nets.reward.net)
        # Inputs are [s, a]; hidden units: relu(a + .6), relu(-a - .6), relu(a - .5), relu(.5 - a)
        first.weight[:, 1] = torch.tensor([1.0, -1.0, 1.0, -1.0])
        first.bias[:] = torch.tensor([0.6, -0.6, -0.5, 0.5])
        second.weight[:] = torch.tensor([[-5.0, -5.0, 0.0, 0.0], [0.0, 0.0, -10.0, -10.0]])
        second.bias[:] = 1.0
        out.weight[:] = torch.tensor([[1.0, 2.0]])
    return nets
