"""clearnav's test suite, a package so that its modules import as ``tests.<dir>.<module>``.

Shared helpers live in :mod:`tests.support` and are imported absolutely
(``from tests.support.oracles import dijkstra_cost``); pytest runs in importlib
mode and never adds a test folder to ``sys.path``.
"""
