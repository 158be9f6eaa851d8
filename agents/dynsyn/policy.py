"""The DynSyn actor: a group action plus bounded per-muscle corrections (paper Sec. 4.2 and Figure 4).

Symbols: N_m muscles, N_g groups (a partition of the muscles), h the actor trunk's latent.

* Group head: a_G = tanh(u), u ~ N(mu_G(h), sigma_G(h)), N_g dimensions (SB3's squashed Gaussian).
* Weight head: w_hat ~ N(mu_w, exp(weight_log_std)), N_m - N_g dimensions, one per muscle that is
  not the lowest-index member of its group, in group-concatenation order (group 0's members 1..,
  then group 1's, ...). ``weight_log_std`` is a fixed constant (0.5 upstream), not learned.
  ``weight_network`` says where mu_w comes from: ``"shared"`` (default, as the upstream code
  whose results the paper reports) a linear head on the trunk's latent h, beside the group
  head; ``"separate"`` its own MLP from the features, with the trunk's architecture, as
  Figure 4 draws it ("separate MLPs are used to generate the parameters of two Gaussian
  distributions"). The separate network is one ``nn.Sequential`` (SB3's ``create_mlp``).
  See ``docs/decisions.md``.
* Muscle m in group g: a_m = a_G[g] for the first member, a_G[g] * (1 + clip(kappa tanh(w_hat), -c, c))
  for the others; kappa = ``weight_scale`` = 0.1; then a = clip(a, -1, 1) in the env's muscle order.
* c is the weight bound, a buffer set by the training schedule (agents.dynsyn.agent); with c = 0
  every muscle takes exactly its group's action.
* The log-probability (entropy term of SAC) covers the group distribution only.

The expansion is two gathers on precomputed index tensors: no Python loop per step.
"""
from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.sac.policies import LOG_STD_MAX, LOG_STD_MIN, Actor, SACPolicy
from torch import nn

from agents.common.update import squashed_gaussian_sample
from synergy.grouping import group_of_muscle as muscle_groups, partition


def validate_groups(groups, n_muscles: int) -> list[list[int]]:
    """Groups as sorted lists of ints, sorted by first member; raises ValueError unless a partition of range(n_muscles)."""
    return partition(groups, n_muscles)


def expansion_indices(groups: list[list[int]], n_muscles: int) -> tuple[np.ndarray, np.ndarray]:
    """(group_of_muscle, weight_column) for :meth:`DynSynActor.expand`.

    ``weight_column[m]`` indexes ``[ones(N_g) | weights(N_m - N_g)]``: the first member of group g
    reads column g (weight 1), the k-th non-first muscle in group-concatenation order reads N_g + k.
    """
    group_of_muscle = muscle_groups(groups, n_muscles)
    weight_column = np.empty(n_muscles, dtype=np.int64)
    n_groups = len(groups)
    k = 0
    for g, group in enumerate(groups):
        weight_column[group[0]] = g
        for m in group[1:]:
            weight_column[m] = n_groups + k
            k += 1
    return group_of_muscle, weight_column


WEIGHT_NETWORKS = ("shared", "separate")


def check_weight_network(value: str) -> str:
    if value not in WEIGHT_NETWORKS:
        raise ValueError(f"DynSyn weight_network must be one of {', '.join(WEIGHT_NETWORKS)}, got {value!r}")
    return value


class DynSynActor(Actor):
    """SB3 SAC actor whose action is the DynSyn expansion of a group action (module docstring)."""

    def __init__(self, *args, groups: list[list[int]], weight_scale: float = 0.1, weight_log_std: float = 0.5,
                 weight_network: str = "shared", **kwargs):
        check_weight_network(weight_network)
        super().__init__(*args, **kwargs)
        if self.use_sde:
            raise ValueError("DynSynActor does not support gSDE")
        n_muscles = int(self.action_space.shape[0])
        self.groups = validate_groups(groups, n_muscles)
        self.n_groups = len(self.groups)
        self.n_weights = n_muscles - self.n_groups
        self.weight_scale = float(weight_scale)
        self.weight_log_std = float(weight_log_std)
        self.weight_network = weight_network
        last_dim = self.net_arch[-1] if len(self.net_arch) > 0 else self.features_dim
        # Replace SB3's per-muscle heads with per-group heads, and add the weight head: on the same
        # trunk (shared) or as its own MLP from the features (separate).
        self.action_dist = SquashedDiagGaussianDistribution(self.n_groups)
        self.mu = nn.Linear(last_dim, self.n_groups)
        self.log_std = nn.Linear(last_dim, self.n_groups)
        if weight_network == "shared":
            self.weight_mu = nn.Linear(last_dim, self.n_weights)
        else:
            self.weight_net = nn.Sequential(*create_mlp(self.features_dim, self.n_weights, list(self.net_arch), self.activation_fn))
        group_of_muscle, weight_column = expansion_indices(self.groups, n_muscles)
        self.register_buffer("group_of_muscle", th.as_tensor(group_of_muscle))
        self.register_buffer("weight_column", th.as_tensor(weight_column))
        self.register_buffer("weight_bound", th.zeros(()))

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(groups=self.groups, weight_scale=self.weight_scale, weight_log_std=self.weight_log_std,
                    weight_network=self.weight_network)
        return data

    def set_weight_bound(self, bound: float) -> None:
        """c: corrections are clipped to [-c, c]; c = 0 makes every muscle follow its group exactly."""
        self.weight_bound.fill_(float(bound))

    def expand(self, group_action: th.Tensor, raw_weights: th.Tensor) -> th.Tensor:
        """Muscle actions (batch, N_m) from group actions (batch, N_g) and unsquashed weights (batch, N_m - N_g)."""
        bound = self.weight_bound
        weights = 1.0 + th.clamp(self.weight_scale * th.tanh(raw_weights), -bound, bound)
        columns = th.cat([th.ones_like(group_action), weights], dim=1)
        muscle_action = group_action[:, self.group_of_muscle] * columns[:, self.weight_column]
        return th.clamp(muscle_action, -1.0, 1.0)

    def _heads(self, obs):
        features = self.extract_features(obs, self.features_extractor)
        latent = self.latent_pi(features)
        mean = self.mu(latent)
        log_std = th.clamp(self.log_std(latent), LOG_STD_MIN, LOG_STD_MAX)
        weight_mean = self.weight_mu(latent) if self.weight_network == "shared" else self.weight_net(features)
        return mean, log_std, weight_mean

    def _weights(self, weight_mean: th.Tensor, deterministic: bool) -> th.Tensor:
        if deterministic:
            return weight_mean
        return weight_mean + float(np.exp(self.weight_log_std)) * th.randn_like(weight_mean)

    def forward(self, obs, deterministic: bool = False) -> th.Tensor:
        mean, log_std, weight_mean = self._heads(obs)
        group_action = self.action_dist.actions_from_params(mean, log_std, deterministic=deterministic)
        return self.expand(group_action, self._weights(weight_mean, deterministic))

    def action_log_prob(self, obs) -> tuple[th.Tensor, th.Tensor]:
        mean, log_std, weight_mean = self._heads(obs)
        # SB3's squashed-Gaussian sample and log-probability, bit for bit, in closed form
        group_action, log_prob = squashed_gaussian_sample(mean, log_std)
        return self.expand(group_action, self._weights(weight_mean, False)), log_prob


class DynSynPolicy(SACPolicy):
    """SB3 ``SACPolicy`` with a :class:`DynSynActor`; the critics see all N_m muscle actions."""

    def __init__(self, *args, groups: list[list[int]], weight_scale: float = 0.1, weight_log_std: float = 0.5,
                 weight_network: str = "shared", **kwargs):
        self._dynsyn_kwargs = {"groups": groups, "weight_scale": weight_scale, "weight_log_std": weight_log_std,
                               "weight_network": check_weight_network(weight_network)}
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor=None) -> DynSynActor:
        actor_kwargs = self._update_features_extractor(self.actor_kwargs, features_extractor)
        return DynSynActor(**actor_kwargs, **self._dynsyn_kwargs).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(self._dynsyn_kwargs)
        return data
