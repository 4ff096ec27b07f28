"""What moves one robot: gait, walk, skills and the per-robot player loop."""
