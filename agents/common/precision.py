"""Numerical precision of the networks: fp32, or bf16 autocast where the CPU computes bf16 natively.

Config key ``precision`` (``agents/configs/sac.yaml``):

* ``fp32``: everything in float32 (SB3's behaviour).
* ``bf16``: the forward and backward passes of every MLP and linear head of the actor and the
  critics run under ``torch.autocast("cpu", dtype=torch.bfloat16)``; each module's output is cast
  back to float32, so the squashed-Gaussian distribution, log-probabilities, entropy term,
  losses, weights (the "master" copy), gradients as stored and Adam's moments stay float32.
  Refused with a clear error on a CPU without native bf16 arithmetic, where it would be
  emulated and slower than fp32.
* ``auto``: ``bf16`` where the CPU has it natively, else ``fp32``.

Native bf16 means the CPU advertises AMX-BF16 or AVX512-BF16 (x86) or the BF16 extension
(aarch64) in ``/proc/cpuinfo``. ``torch.backends.cpu.get_cpu_capability()`` only reports the
vector ISA (e.g. ``AVX512``), which a CPU without bf16 dot products also reports.

The conversion swaps the class of each converted module for a subclass whose ``forward`` wraps
the original one; parameters, buffers and ``state_dict`` keys are unchanged, so checkpoints of
fp32 and bf16 runs have the same layout.
"""
from __future__ import annotations

import functools
import platform
from pathlib import Path
from typing import Any

import torch as th
from torch import nn

PRECISIONS = ("fp32", "bf16", "auto")
_NATIVE_FLAGS = {"x86_64": ("amx_bf16", "avx512_bf16"), "aarch64": ("bf16",)}


@functools.lru_cache(maxsize=1)
def cpu_info() -> dict[str, Any]:
    """The CPU's model name, architecture and bf16 capability, as recorded in result entries."""
    machine = platform.machine().lower()
    machine = {"amd64": "x86_64", "arm64": "aarch64"}.get(machine, machine)
    model, flags = platform.processor() or machine, set()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text(errors="replace").splitlines():
            key, _, value = line.partition(":")
            key = key.strip().lower()
            if key == "model name" and value.strip():
                model = value.strip()
            elif key in ("flags", "features") and not flags:
                flags = set(value.split())
    native = [flag for flag in _NATIVE_FLAGS.get(machine, ()) if flag in flags]
    return {"model": model, "arch": machine, "bf16_native": bool(native), "bf16_flags": native,
            "torch_capability": th.backends.cpu.get_cpu_capability()}


def resolve_precision(requested: str) -> str:
    """``fp32`` or ``bf16`` for the config value ``requested`` on this CPU (module docstring)."""
    if requested not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {requested!r}")
    native = cpu_info()["bf16_native"]
    if requested == "auto":
        return "bf16" if native else "fp32"
    if requested == "bf16" and not native:
        info = cpu_info()
        raise ValueError(
            f"precision 'bf16' needs a CPU with native bf16 arithmetic ({' or '.join(_NATIVE_FLAGS.get(info['arch'], ('none known',)))}); "
            f"this {info['arch']} CPU ({info['model']}) has none, so bf16 would be emulated and slower; "
            "use precision=auto or precision=fp32"
        )
    return requested


def _autocast_forward(self, *args, **kwargs):
    if th.is_autocast_enabled("cpu") and th.get_autocast_dtype("cpu") == th.bfloat16:
        # inside the update's region of one loss (agents.common.update): the weights' casts are
        # cached there, so each is cast once per region, not at every module call
        return self._fp32_class.forward(self, *args, **kwargs).float()
    with th.autocast("cpu", dtype=th.bfloat16):
        out = self._fp32_class.forward(self, *args, **kwargs)
    return out.float()


class Bf16Sequential(nn.Sequential):
    """An ``nn.Sequential`` computing under bf16 autocast, returning float32."""

    _fp32_class = nn.Sequential
    forward = _autocast_forward


class Bf16Linear(nn.Linear):
    """An ``nn.Linear`` computing under bf16 autocast, returning float32."""

    _fp32_class = nn.Linear
    forward = _autocast_forward


_BF16_CLASSES = {nn.Sequential: Bf16Sequential, nn.Linear: Bf16Linear}


def convert_to_bf16(module: nn.Module) -> int:
    """Convert every ``nn.Sequential`` and ``nn.Linear`` in ``module`` that no converted module contains.

    Returns how many modules were converted. Running it twice converts nothing more.
    """
    converted = 0
    for child in module.children():
        if type(child) in _BF16_CLASSES:
            child.__class__ = _BF16_CLASSES[type(child)]
            converted += 1
        elif type(child) not in _BF16_CLASSES.values():
            converted += convert_to_bf16(child)
    return converted


def apply_precision(policy: nn.Module, precision: str) -> None:
    """Set an SB3 SAC policy's actor, critic and target critic to ``precision`` (``fp32`` or ``bf16``)."""
    if precision == "fp32":
        return
    if precision != "bf16":
        raise ValueError(f"apply_precision takes a resolved precision (fp32 or bf16), got {precision!r}")
    for name in ("actor", "critic", "critic_target"):
        if convert_to_bf16(getattr(policy, name)) == 0:
            raise RuntimeError(f"precision bf16: found no linear layer to convert in the policy's {name}")
