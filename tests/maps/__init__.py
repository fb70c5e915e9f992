"""Tests of clearnav.maps (map files and built-in scenarios)."""
