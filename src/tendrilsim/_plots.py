"""The figures behind ``.plot()``: a registry of result kinds that the view floor fills.

A result (``tendrilsim.result``, ``tendrilsim.robot``, ``tendrilsim.climber``) draws itself
through :func:`figure`, which looks its kind up in :data:`PLOTTERS`. The entries are registered by
:mod:`tendrilsim.viz` when it is imported, so no result module imports the views (the floors of
``docs/architecture.md``). The package ``tendrilsim`` (the top floor) sets :data:`loader` to the
import of its views, so ``result.plot()`` works without importing :mod:`tendrilsim.viz` first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from tendrilsim._registry import Registry

__all__ = ["PLOTTERS", "figure", "loader"]

#: result kind (``"tendril"``, ``"robot"``, ``"climber"``) -> ``f(result, which, **kw) -> Figure``
PLOTTERS: Registry[Callable[..., Any]] = Registry("result kind with figures")

#: called once when a kind is not registered yet: imports the module that registers it (set by
#: the package ``tendrilsim``)
loader: Callable[[], object] | None = None


def figure(kind: str, result: object, which: str, **kw: Any) -> Any:
    """The matplotlib figure ``which`` of ``result``, a result of ``kind``.

    Parameters
    ----------
    kind : str
        The result kind, a name of :data:`PLOTTERS`.
    result : object
        The result to draw.
    which : str
        The figure's name (each kind lists its own).
    **kw
        Passed on to the figure function.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if kind not in PLOTTERS and loader is not None:
        loader()
    return PLOTTERS[kind](result, which, **kw)
