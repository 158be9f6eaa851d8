"""The training loop's ``precision`` option (agents/common/precision.py): its resolution from the
CPU's flags, bf16 networks with fp32 state, and the conversion to bf16."""
from __future__ import annotations

import numpy as np
import pytest
import torch as th

from agents.common import precision
from training_helpers import assert_same_state, make, policy_state


def test_precision_resolution_and_refusal(monkeypatch):
    with pytest.raises(ValueError, match="precision must be one of"):
        precision.resolve_precision("fp16")
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": False,
                                                        "bf16_flags": []})
    assert precision.resolve_precision("auto") == "fp32"
    assert precision.resolve_precision("fp32") == "fp32"
    with pytest.raises(ValueError, match="native bf16.*Test CPU.*precision=auto or precision=fp32"):
        precision.resolve_precision("bf16")
    with pytest.raises(ValueError, match="native bf16"):
        make(overlap=False, precision="bf16")
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": True,
                                                        "bf16_flags": ["amx_bf16"]})
    assert precision.resolve_precision("auto") == "bf16"


def test_cpu_info_reads_the_flags():
    info = precision.cpu_info()
    assert set(info) >= {"model", "arch", "bf16_native", "bf16_flags", "torch_capability"}
    assert info["bf16_native"] == bool(info["bf16_flags"])


def test_bf16_computes_the_networks_in_bf16_and_keeps_fp32_state(monkeypatch):
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": True,
                                                        "bf16_flags": ["amx_bf16"]})
    fp32, bf16 = make(overlap=False, precision="fp32", seed=1), make(overlap=False, precision="bf16", seed=1)
    try:
        assert fp32.precision == "fp32" and bf16.precision == "bf16"
        assert list(fp32.model.policy.state_dict()) == list(bf16.model.policy.state_dict())
        assert_same_state(policy_state(fp32), policy_state(bf16))  # same initial weights
        converted = [type(m).__name__ for m in bf16.model.policy.modules() if type(m).__name__.startswith("Bf16")]
        assert "Bf16Sequential" in converted and "Bf16Linear" in converted
        obs = th.as_tensor(np.random.default_rng(0).normal(size=(64, 10)), dtype=th.float32)
        with th.no_grad():
            a32 = fp32.model.actor(obs, deterministic=True)
            a16 = bf16.model.actor(obs, deterministic=True)
        assert a16.dtype == th.float32
        assert not th.equal(a32, a16)  # rounded through bf16...
        assert th.allclose(a32, a16, atol=0.05)  # ...but the same function
        for agent in (fp32, bf16):
            agent.learn(300)
        for agent in (fp32, bf16):
            assert all(p.dtype == th.float32 for p in agent.model.policy.parameters())
            for optimizer in (agent.model.actor.optimizer, agent.model.critic.optimizer):
                for state in optimizer.state.values():
                    assert state["exp_avg"].dtype == th.float32 and state["exp_avg_sq"].dtype == th.float32
        assert bf16.model._n_updates == fp32.model._n_updates > 0
    finally:
        fp32.close()
        bf16.close()


def test_convert_to_bf16_is_idempotent_and_keeps_parameters():
    module = th.nn.Sequential(th.nn.Linear(4, 8), th.nn.ReLU(), th.nn.Linear(8, 2))
    holder = th.nn.Module()
    holder.trunk, holder.head = module, th.nn.Linear(2, 1)
    before = {k: v.clone() for k, v in holder.state_dict().items()}
    assert precision.convert_to_bf16(holder) == 2
    assert precision.convert_to_bf16(holder) == 0
    assert_same_state(before, holder.state_dict())
    out = holder.head(holder.trunk(th.ones(3, 4)))
    assert out.dtype == th.float32
    out.sum().backward()
    assert holder.trunk[0].weight.grad.dtype == th.float32


def test_a_run_goes_on_in_the_mode_it_started_in_on_a_machine_that_would_choose_another(monkeypatch, tmp_path, capsys):
    """``Agent(training=...)`` (what the harness's ``make_in_mode``/``load_in_mode`` pass): the
    precision ``auto`` and the default worker count take the run's recorded values, not this
    machine's; the config and its hash stay the same; a CPU that cannot train in the run's
    precision is refused in one line before any checkpoint is read."""
    from agents.common import agent as agent_module
    from agents.common.vec_env import usable_cores
    from agents.sac import SACAgent
    from training_helpers import CONFIG, ENV, N_ENVS

    def machine(native):
        info = {"model": "Test CPU", "arch": "x86_64", "bf16_native": native, "bf16_flags": ["amx_bf16"] * native}
        for module in (precision, agent_module):
            monkeypatch.setattr(module, "cpu_info", lambda: info)

    overrides = {**{k: v for k, v in CONFIG.items() if k != "n_workers"}, "overlap": False, "precision": "auto"}
    run_mode = {"precision": "fp32", "overlap": False, "sampler_workers": 1}
    machine(native=True)
    here = SACAgent(ENV, seed=3, config_overrides=overrides, n_envs=N_ENVS)
    kept = SACAgent(ENV, seed=3, config_overrides=overrides, n_envs=N_ENVS, training=run_mode)
    try:
        assert here.training_mode() == {"precision": "bf16", "overlap": False, "sampler_workers": usable_cores()}
        assert kept.training_mode() == run_mode and kept.config_hash == here.config_hash
        kept.learn(200)
        kept.save_checkpoint(tmp_path / "ckpt")
    finally:
        here.close()
        kept.close()
    again = SACAgent.load_checkpoint(tmp_path / "ckpt", training=run_mode)
    machines = SACAgent.load_checkpoint(tmp_path / "ckpt")  # without the run's mode: this machine's
    try:
        assert again.training_mode() == run_mode and again.num_timesteps == 200
        assert machines.training_mode()["precision"] == "bf16"
    finally:
        again.close()
        machines.close()
    machine(native=False)
    capsys.readouterr()
    with pytest.raises(ValueError, match=r"^this run's seeds trained in precision 'bf16' .*Test CPU\) has no native "
                                         r"bf16 to go on in: continue the run on a CPU with it") as info:
        SACAgent.load_checkpoint(tmp_path / "ckpt", training={**run_mode, "precision": "bf16"})
    assert "\n" not in str(info.value) and "not usable" not in capsys.readouterr().err
