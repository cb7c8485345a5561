"""Motion sources that stand in for a person wearing the headset."""
