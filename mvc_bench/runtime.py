"""Run settings: the numerics every entry point computes with.

`mvc train`, `transfer`, `eval`, `demo` and `bench`, and each bench run on a Ray worker, call
`apply_run_settings` before any network runs, so one agent computes the same way whichever
command (or worker) runs it. torch is imported here only when the function is called:
``import mvc_bench`` stays free of it.
"""

from __future__ import annotations

import platform

# The instruction sets that decide how torch's CPU kernels round here: AMX and AVX-512 bf16 run
# the planner's bf16 GEMMs natively, and the fp32 kernels differ between AVX2 and AVX-512.
ISA_FLAGS = ("avx2", "fma", "avx512f", "avx512_bf16", "amx_bf16")


def apply_run_settings(threads: int = 1) -> dict[str, object]:
    """Set torch's CPU thread count and flush denormals; return the settings applied.

    One thread is the fastest for this project's network sizes on a shared machine, and fixing
    it keeps results independent of the worker they ran on. Tiny Adam moments and TD errors go
    denormal; flushing them to zero avoids a ~10x slow path on x86 CPUs. Without torch (an agent
    of another framework) there is nothing to set.
    """
    if isinstance(threads, bool) or not isinstance(threads, int) or threads <= 0:
        raise ValueError(f"threads must be a positive integer, got {threads!r}")
    try:
        import torch
    except ImportError:
        return {"threads": threads, "flush_denormal": False, "torch": "not installed"}
    torch.set_num_threads(threads)
    flushed = bool(torch.set_flush_denormal(True))
    return {"threads": threads, "flush_denormal": flushed}


def cpu(cpuinfo: str = "/proc/cpuinfo") -> dict[str, object]:
    """The CPU a result was computed on: its model name and which of `ISA_FLAGS` it has.

    Runs of one config on two CPUs can differ from the first updates on (their fp32 kernels
    round in another order), so every benchmark record names its CPU. Read from ``cpuinfo``
    (Linux); elsewhere the model is `platform.processor()` and the flags are unknown (None).
    """
    try:
        with open(cpuinfo) as f:
            text = f.read()
    except OSError:
        return {"model": platform.processor() or "unknown", "isa": None}
    model, flags = "unknown", set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "model name" and model == "unknown":
            model = value.strip()
        elif key.strip() == "flags" and not flags:
            flags = set(value.split())
    return {"model": model, "isa": [flag for flag in ISA_FLAGS if flag in flags]}
