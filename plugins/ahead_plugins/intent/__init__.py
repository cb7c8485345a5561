"""Built-in intent plugins."""
