"""DynSyn's weight head: on the actor's trunk (upstream, default) or its own MLP (Figure 4)."""
from __future__ import annotations

import gymnasium
import numpy as np
import pytest
import torch as th
from torch import nn

from agents.registry import load_config
from agents.dynsyn.policy import DynSynPolicy

N_MUSCLES, N_OBS = 7, 5
GROUPS = [[0, 3], [1, 2, 6], [4], [5]]


def _policy(weight_network: str | None) -> DynSynPolicy:
    th.manual_seed(0)
    extra = {} if weight_network is None else {"weight_network": weight_network}
    return DynSynPolicy(
        gymnasium.spaces.Box(-np.inf, np.inf, (N_OBS,), np.float32),
        gymnasium.spaces.Box(-1.0, 1.0, (N_MUSCLES,), np.float32),
        lambda _: 1e-3,
        net_arch=[16, 8],
        groups=GROUPS,
        **extra,
    )


def test_the_default_is_the_upstream_shared_trunk():
    assert load_config("dynsyn", "musclebench/MyoLegsWalk-v0").weight_network == "shared"
    actor = _policy(None).actor
    assert actor.weight_network == "shared"
    assert isinstance(actor.weight_mu, nn.Linear) and actor.weight_mu.in_features == 8
    assert not hasattr(actor, "weight_net")


def _weight_mean_gradients(actor) -> tuple[float, float]:
    """|d weight mean / d trunk parameters|, |d weight mean / d weight-network parameters|."""
    actor.zero_grad()
    obs = th.randn(4, N_OBS)
    _, _, weight_mean = actor._heads(obs)
    weight_mean.square().sum().backward()
    trunk = sum(float(p.grad.abs().sum()) for p in actor.latent_pi.parameters() if p.grad is not None)
    own = actor.weight_mu if actor.weight_network == "shared" else actor.weight_net
    head = sum(float(p.grad.abs().sum()) for p in own.parameters() if p.grad is not None)
    return trunk, head


def test_separate_weight_network_is_its_own_sequential_mlp():
    actor = _policy("separate").actor
    assert isinstance(actor.weight_net, nn.Sequential)  # one nn.Sequential, as SB3's create_mlp builds
    linears = [m for m in actor.weight_net if isinstance(m, nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(N_OBS, 16), (16, 8), (8, N_MUSCLES - len(GROUPS))]
    trunk_ids = {id(p) for p in actor.latent_pi.parameters()}
    assert trunk_ids.isdisjoint(id(p) for p in actor.weight_net.parameters())
    trunk, head = _weight_mean_gradients(actor)
    assert trunk == 0.0 and head > 0.0  # the weight mean does not go through the trunk


def test_shared_weight_head_reads_the_trunk():
    trunk, head = _weight_mean_gradients(_policy("shared").actor)
    assert trunk > 0.0 and head > 0.0


@pytest.mark.parametrize("weight_network", ["shared", "separate"])
def test_both_variants_act_and_rebuild_from_their_constructor_parameters(weight_network):
    policy = _policy(weight_network)
    actor = policy.actor
    actor.set_weight_bound(0.1)
    obs = th.randn(3, N_OBS)
    action, log_prob = actor.action_log_prob(obs)
    assert action.shape == (3, N_MUSCLES) and log_prob.shape == (3,)
    assert float(action.detach().abs().max()) <= 1.0
    rebuilt = type(actor)(**actor._get_constructor_parameters())
    rebuilt.load_state_dict(actor.state_dict())
    assert rebuilt.weight_network == weight_network
    th.testing.assert_close(rebuilt(obs, deterministic=True), actor(obs, deterministic=True))


def test_an_unknown_weight_network_is_named():
    with pytest.raises(ValueError, match="weight_network must be one of shared, separate, got 'twin'"):
        _policy("twin")
