"""The approximated Sony AIBO ERS-7: `ers7.xml`, `scene.xml` and `constants` (pure Python)."""
