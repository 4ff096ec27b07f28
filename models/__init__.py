"""Robot models: MJCF files and their name constants."""
