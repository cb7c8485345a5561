"""Data collection (paper III-B.2): cue trials to a headset, record each one, redo or advance.

``collector`` is the I/O-free state machine; ``stage`` puts it at the front of the service pipeline
and writes each recorded trial as an episode of a dataset (see ahead.data).
"""
