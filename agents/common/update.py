"""The SAC gradient update of every agent (SB3's ``SAC.train`` with the same losses, leaner).

:func:`sac_update` runs ``gradient_steps`` SAC updates on a :class:`agents.common.loop.MuscleSAC`
model. The losses, their order and the random draws are SB3's (``stable_baselines3`` 2.x
``SAC.train``): per step, the actor samples actions and log-probabilities for the batch's
observations, the entropy coefficient takes its step, the target is computed without gradients
from the next observations and the target critics, the critics take their step, then the actor
takes its step against the updated critics, then the Polyak update of the target critics.
What differs, and why it is faster (docs/agents.md, "The learner's update"):

* **The critics are detached in the actor loss.** SB3 back-propagates the actor loss into the
  critics' weights too and throws those gradients away (the critics' next step zeroes them).
  Here the critics' parameters do not require gradients during the actor loss: the gradient
  that reaches the actor is the same, bit for bit, and the critics' weight gradients are not
  computed (a sixth of the update's matrix products at Legs-Walk's sizes).
* **The actor's log-probability in closed form** (:func:`squashed_gaussian_sample`): SB3's
  squashed Gaussian, the same operations in the same order, without building a
  ``torch.distributions.Normal`` whose argument checks read tensors back into Python on every
  call. Bit for bit SB3's values and gradients.
* **No per-step ``.item()``**: the logged losses are kept as tensors and averaged once per call.
* **Adam fused** (``torch.optim.Adam(fused=True)``, set in ``agents.common.agent``) and the
  **Polyak update as two ``torch._foreach`` calls** (bit for bit SB3's ``polyak_update``).
* **The replay fetch in float32, one gather for all the call's steps**
  (:meth:`agents.common.replay.CompactReplayBuffer.sample_steps`): the observation normalization
  with a float32 mean and inverse standard deviation computed once per call, where SB3 deep-copies
  the batch and normalizes it in float64. The random draws are SB3's, in SB3's order. The
  normalized observations differ from SB3's by float32 rounding (at most a few units in the last
  place), which is the one change of numerics here.
* **bf16**: one autocast region around each loss's forward pass instead of one per module call,
  so each weight is cast to bf16 once per region (autocast caches the casts of weights inside a
  region). The modules still return float32 (``agents.common.precision``): the values are those of
  the per-module regions.

A replay buffer whose class draws its samples otherwise (DEP-RL's n-step returns) is sampled
through its own ``sample`` once per step, as in SB3, and the batch cast to float32.
"""
from __future__ import annotations

import contextlib
import math
from typing import Any

import torch as th
from stable_baselines3.sac.policies import Actor
from torch.nn import functional as F

from agents.common.replay import CompactReplayBuffer

_LOG_SQRT_2PI = math.log(math.sqrt(2 * math.pi))
SQUASH_EPSILON = 1e-6  # SB3's SquashedDiagGaussianDistribution epsilon


def squashed_gaussian_sample(mean: th.Tensor, log_std: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
    """(tanh(u), log p(tanh(u))) with u ~ N(mean, exp(log_std)), reparametrized.

    The operations of SB3's ``SquashedDiagGaussianDistribution.log_prob_from_params`` (with
    ``torch.distributions.Normal``'s ``rsample`` and ``log_prob``) in their order, so that the
    random draw, the values and the gradients are SB3's bit for bit, but without the
    distribution objects and their argument validation.
    """
    std = log_std.exp()
    noise = th.empty_like(mean).normal_()
    gaussian = mean + noise * std
    action = th.tanh(gaussian)
    log_prob = -((gaussian - mean) ** 2) / (2 * std**2) - std.log() - _LOG_SQRT_2PI
    log_prob = log_prob.sum(dim=1) - th.sum(th.log(1 - action**2 + SQUASH_EPSILON), dim=1)
    return action, log_prob


def actor_action_log_prob(actor: Any, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
    """The actor's sampled action and log-probability for ``obs``: the closed form for SB3's own
    ``Actor`` (without gSDE), the actor's ``action_log_prob`` otherwise (DynSyn's uses the closed
    form itself)."""
    if (not actor.use_sde and type(actor).action_log_prob is Actor.action_log_prob
            and type(actor).get_action_dist_params is Actor.get_action_dist_params):
        mean, log_std, _ = actor.get_action_dist_params(obs)
        return squashed_gaussian_sample(mean, log_std)
    return actor.action_log_prob(obs)


def polyak_update(params: list[th.Tensor], targets: list[th.Tensor], tau: float) -> None:
    """target = (1 - tau) target + tau param, as SB3's ``polyak_update`` (same operations per tensor)."""
    if not targets:
        return
    with th.no_grad():
        th._foreach_mul_(targets, 1.0 - tau)
        th._foreach_add_(targets, params, alpha=tau)


def autocast_region(precision: str):
    """One bf16 autocast region (``precision`` bf16), or nothing."""
    if precision == "bf16":
        return th.autocast("cpu", dtype=th.bfloat16)
    return contextlib.nullcontext()


@contextlib.contextmanager
def frozen(parameters: list[th.Tensor]):
    """``parameters`` do not require gradients inside (the critics in the actor loss)."""
    flags = [p.requires_grad for p in parameters]
    for p in parameters:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p, flag in zip(parameters, flags, strict=True):
            p.requires_grad_(flag)


def fetch_batches(model: Any, batch_size: int, steps: int) -> list[tuple[th.Tensor, ...]]:
    """``steps`` batches (observations, actions, next observations, dones, rewards, discounts or
    None), float32, drawn as SB3's ``steps`` calls of ``replay_buffer.sample`` draw them: in one
    gather from the compact buffer, else (:func:`sb3_batches`) through the buffer's ``sample``."""
    buffer = model.replay_buffer
    if isinstance(buffer, CompactReplayBuffer) and type(buffer)._get_samples is CompactReplayBuffer._get_samples:
        return buffer.sample_steps(batch_size, steps, model._vec_normalize_env)
    return sb3_batches(model, batch_size, steps)


def sb3_batches(model: Any, batch_size: int, steps: int) -> list[tuple[th.Tensor, ...]]:
    """The batches of SB3's ``steps`` calls of ``replay_buffer.sample`` (one per step), as float32."""
    batches = []
    for _ in range(steps):
        data = model.replay_buffer.sample(batch_size, env=model._vec_normalize_env)
        discounts = data.discounts.float() if data.discounts is not None else None
        batches.append((data.observations.float(), data.actions.float(), data.next_observations.float(),
                        data.dones.float(), data.rewards.float(), discounts))
    return batches


def sac_update(model: Any, gradient_steps: int, batch_size: int) -> None:
    """``gradient_steps`` SAC updates of ``model`` (module docstring); logs what SB3 logs."""
    policy, actor, critic, critic_target = model.policy, model.actor, model.critic, model.critic_target
    policy.set_training_mode(True)
    optimizers = [actor.optimizer, critic.optimizer]
    if model.ent_coef_optimizer is not None:
        optimizers.append(model.ent_coef_optimizer)
    model._update_learning_rate(optimizers)
    precision = getattr(model, "precision", "fp32")
    cached = getattr(model, "_update_tensors", None)
    if cached is None or cached[0] is not critic or cached[1] is not critic_target:  # built once per policy
        cached = model._update_tensors = (critic, critic_target, list(critic.parameters()),
                                          list(critic_target.parameters()), list(model.batch_norm_stats),
                                          list(model.batch_norm_stats_target))
    critic_params, targets, norm_stats, norm_targets = cached[2:]
    learn_ent_coef = model.ent_coef_optimizer is not None and model.log_ent_coef is not None
    ent_coef_losses, ent_coefs, actor_losses, critic_losses = [], [], [], []

    for gradient_step, batch in enumerate(fetch_batches(model, batch_size, gradient_steps)):
        observations, actions, next_observations, dones, rewards, discounts = batch
        discount = discounts if discounts is not None else model.gamma
        # the coefficient before its own step enters the target and the actor loss, as in SB3
        ent_coef = th.exp(model.log_ent_coef.detach()) if learn_ent_coef else model.ent_coef_tensor
        ent_coefs.append(ent_coef)
        # one region for the forward passes of the critic loss: the actor's weights are cast
        # once for both of its calls (the first with gradients, as autocast caches it)
        with autocast_region(precision):
            actions_pi, log_prob = actor_action_log_prob(actor, observations)
            with th.no_grad():
                next_actions, next_log_prob = actor_action_log_prob(actor, next_observations)
                next_q_values = th.cat(critic_target(next_observations, next_actions), dim=1)
                next_q_values, _ = th.min(next_q_values, dim=1, keepdim=True)
                next_q_values = next_q_values - ent_coef * next_log_prob.reshape(-1, 1)
                target_q_values = rewards + (1 - dones) * discount * next_q_values
            current_q_values = critic(observations, actions)
        log_prob = log_prob.reshape(-1, 1)

        if learn_ent_coef:
            ent_coef_loss = -(model.log_ent_coef * (log_prob + model.target_entropy).detach()).mean()
            ent_coef_losses.append(ent_coef_loss.detach())
            model.ent_coef_optimizer.zero_grad()
            ent_coef_loss.backward()
            model.ent_coef_optimizer.step()

        critic_loss = 0.5 * sum(F.mse_loss(current_q, target_q_values) for current_q in current_q_values)
        critic_losses.append(critic_loss.detach())
        critic.optimizer.zero_grad()
        critic_loss.backward()
        critic.optimizer.step()

        # the critics' weights get no gradient from the actor loss (SB3 computes and discards it)
        with frozen(critic_params), autocast_region(precision):
            q_values_pi = th.cat(critic(observations, actions_pi), dim=1)
        min_qf_pi, _ = th.min(q_values_pi, dim=1, keepdim=True)
        actor_loss = (ent_coef * log_prob - min_qf_pi).mean()
        actor_losses.append(actor_loss.detach())
        actor.optimizer.zero_grad()
        actor_loss.backward()
        actor.optimizer.step()

        if gradient_step % model.target_update_interval == 0:
            polyak_update(critic_params, targets, model.tau)
            polyak_update(norm_stats, norm_targets, 1.0)  # running statistics copied, as SB3 does

    model._n_updates += gradient_steps
    logger = model.logger
    logger.record("train/n_updates", model._n_updates, exclude="tensorboard")
    logger.record("train/ent_coef", _mean(ent_coefs))
    logger.record("train/actor_loss", _mean(actor_losses))
    logger.record("train/critic_loss", _mean(critic_losses))
    if ent_coef_losses:
        logger.record("train/ent_coef_loss", _mean(ent_coef_losses))


def _mean(values: list[th.Tensor]) -> float:
    return float(th.stack([v.reshape(()) for v in values]).double().mean()) if values else float("nan")


