"""Exceptions of tendrilsim."""

from __future__ import annotations

__all__ = ["InputError", "WorkLimitError"]


class InputError(ValueError):
    """Invalid user input (scenario file, CLI flag, preset name).

    The command line prints the message and exits with status 2, without a traceback.

    Parameters
    ----------
    problems : list of str or str
        One message per problem, each naming the field, the value and what is allowed.
    """

    def __init__(self, problems: list[str] | str) -> None:
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("\n".join(self.problems))


class WorkLimitError(InputError):
    """A computation reached its work limit; the message says what to reduce (CLI: exit 2)."""
