"""Run settings: the numerics every entry point computes with.

`mvc train`, `transfer`, `eval`, `demo` and `bench`, and each bench run on a Ray worker, call
`apply_run_settings` before any network runs, so one agent computes the same way whichever
command (or worker) runs it. torch is imported here only when the function is called:
``import mvc_bench`` stays free of it.
"""

from __future__ import annotations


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
