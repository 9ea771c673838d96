"""Exceptions raised when a numerical check fails or an input is out of range."""


class SlumpError(Exception):
    """Base class of every error raised by the project."""


class InputError(SlumpError, ValueError):
    """An argument is out of the documented range (NaN, inf, dps < 5, N < 1, ...)."""


class CheckFailed(SlumpError, ArithmeticError):
    """A computed value failed its residual or second-precision check."""


class UnitError(SlumpError, TypeError):
    """Quantities of different units were added, subtracted or compared (or a unit string
    could not be read); nothing is converted silently."""
