"""Camera plugins for perception (entry-point group ``ahead.camera``)."""
