"""``ahead report``: per-session and per-trial measures of a recorded session (a headset, a replay or a
simulation), from the recording alone, without any simulated truth (docs/report.md).

* :mod:`ahead.report.reaction`: the paper's reaction rule (IV-B), shared with the simulated study;
* :mod:`ahead.report.session`: a recording's messages -> a :class:`~ahead.report.session.Session`
  (frames as arrays, the server's messages, metadata), and its frame statistics;
* :mod:`ahead.report.trials`: trials (grasp ... release), onsets, robot timings, React, commits;
* :mod:`ahead.report.accuracy`: the intent's Top-1 against time to the event and palm distance;
* :mod:`ahead.report.pool`: sessions pooled per participant and condition;
* :mod:`ahead.report.write`: ``report.md`` and ``report.json``; :mod:`ahead.report.figures`: the plots;
* :mod:`ahead.report.build`: the whole report of a set of recordings; :mod:`ahead.report.commands`: the CLI.

This package imports nothing heavy at import time (matplotlib only in ``figures``).
"""
