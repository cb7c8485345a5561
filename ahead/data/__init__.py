"""Datasets: episodes (one trial each, stored as MCAP like any session), windows and their labels.

An *episode* is one trial from its start signal to the release, with the scene it happened in. The
same reader serves synthetic datasets (``ahead dataset generate``), collected ones (``ahead collect``)
and plain session recordings (``ahead serve``), so every source is interchangeable.
"""
