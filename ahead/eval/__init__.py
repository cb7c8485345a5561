"""Offline intent-prediction evaluation (paper IV-A, Table II): pure numpy metrics and their report."""
