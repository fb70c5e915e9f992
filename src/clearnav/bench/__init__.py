"""Benchmarks as a library: the paper's table, clearance scenarios, MovingAI suites, ROS maps.

Each benchmark returns plain dataclasses / dicts; printing, CSV/JSON and figures
are the CLI's and :mod:`clearnav.viz`'s business.
"""
