"""The session pipeline: typed stages over one session state, from validated client messages to the sink."""

from ahead.pipeline.items import Collect, EventIn, FrameIn, SelectIn, Sink
from ahead.pipeline.runner import Pipeline, StageFailed
from ahead.pipeline.state import SessionState

__all__ = ["Collect", "EventIn", "FrameIn", "Pipeline", "SelectIn", "SessionState", "Sink", "StageFailed"]
