"""Built-in robot plugins."""
