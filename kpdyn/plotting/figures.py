"""Figures of layouts, regions, formations and strategies (to be written)."""

__all__: list[str] = []
