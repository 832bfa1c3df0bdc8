"""costeer: plan with Constraint Action Templates, execute at any level of autonomy."""

__version__ = "0.1.0"

__all__ = ["__version__"]
