"""Offscreen cameras, video writing, overlays and plots."""
