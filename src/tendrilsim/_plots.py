"""The figures behind ``.plot()``: a registry of result kinds that the view floor fills.

A result (``tendrilsim.result``, ``tendrilsim.robot``, ``tendrilsim.climber``) draws itself
through :func:`figure`, which looks its kind up in :data:`PLOTTERS`. The entries are registered by
:mod:`tendrilsim.viz` when it is imported, so no result module imports the views (the floors of
``docs/architecture.md``). The package ``tendrilsim`` (the top floor) sets :data:`loader` to the
import of its views, so ``result.plot()`` works without importing :mod:`tendrilsim.viz` first.
"""

from __future__ import annotations

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing: the package imports this
if TYPE_CHECKING:  # module at its own import, which stays cheap (fast --help)
    from collections.abc import Callable
    from typing import Any

    from tendrilsim._registry import Registry

    #: result kind (``"tendril"``, ``"robot"``, ``"climber"``) -> ``f(result, which, **kw)``
    PLOTTERS: Registry[Callable[..., Any]]

__all__ = ["PLOTTERS", "figure", "loader"]

#: called once when a kind is not registered yet: imports the module that registers it (set by
#: the package ``tendrilsim``)
loader: Callable[[], object] | None = None


def _plotters() -> Registry[Callable[..., Any]]:
    """The registry, made on first use (so that importing this module imports nothing)."""
    reg = globals().get("PLOTTERS")
    if reg is None:
        from tendrilsim._registry import Registry

        reg = globals()["PLOTTERS"] = Registry("result kind with figures")
    return reg


def __getattr__(name: str) -> object:
    if name == "PLOTTERS":
        return _plotters()
    raise AttributeError(f"module 'tendrilsim._plots' has no attribute {name!r}")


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
    plotters = _plotters()
    if kind not in plotters and loader is not None:
        loader()
    return plotters[kind](result, which, **kw)
