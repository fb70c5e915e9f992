"""Tests of clearnav.grid (occupancy and clearance maps)."""
