"""The per-frame pipeline: resample -> head-centric transform -> intent -> (robot), as chained
coroutines connected by bounded queues in one asyncio process.

``items`` are the values that flow between stages, ``stages`` the built-in stages (thin wrappers over
the I/O-free core), ``runner`` the asyncio glue that chains them.
"""

from ahead.pipeline.runner import Pipeline, Stage

__all__ = ["Pipeline", "Stage"]
