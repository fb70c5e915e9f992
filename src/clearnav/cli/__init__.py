"""The ``clearnav`` command line. See ``clearnav --help``."""
