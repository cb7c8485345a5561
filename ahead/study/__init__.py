"""The simulated user study (paper IV-B): conditions, statistics and report."""
