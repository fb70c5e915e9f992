"""Helpers imported by the test modules, always absolutely (``from tests.support.oracles
import dijkstra_cost``). No tests here; fixtures stay in ``tests/conftest.py``.
"""
