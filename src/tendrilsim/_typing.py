"""Names of the plotting library's types that annotations use, resolvable without importing it.

A type checker sees matplotlib's own classes. At run time each name is
``Annotated[Any, "<the class's full name>"]``, so that :func:`typing.get_type_hints` resolves
every annotation of tendrilsim (``Any``; with ``include_extras=True`` the class's name) while
matplotlib stays unimported until something is drawn.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

__all__ = ["Axes", "Axes3D", "Figure"]

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d import Axes3D
else:
    Figure = Annotated[Any, "matplotlib.figure.Figure"]
    Axes = Annotated[Any, "matplotlib.axes.Axes"]
    Axes3D = Annotated[Any, "mpl_toolkits.mplot3d.Axes3D"]
