"""clearnav: clearance-aware grid path planning and navigation for mobile robots."""

__version__ = "0.1.0"
