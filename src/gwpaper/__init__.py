"""gwpaper: random vibration of guideways under groups of vehicles on random surfaces.

Public entry points:
- :func:`gwpaper.solve` -- solve one case (dict or YAML path) into an ``xarray.Dataset``.
"""
__version__ = "0.1.0"


def solve(case, **kwargs):
    """Solve one case; see :func:`gwpaper.solver.solve`."""
    from .solver import solve as _solve

    return _solve(case, **kwargs)


__all__ = ["solve", "__version__"]
