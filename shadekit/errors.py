"""The one exception hierarchy of shadekit.

Every error that shadekit raises on purpose derives from :class:`ShadekitError`,
so ``except shadekit.ShadekitError`` catches all of them.
"""

from __future__ import annotations


class ShadekitError(Exception):
    """Base class of every error shadekit raises on purpose."""


class ValidationError(ShadekitError, ValueError):
    """A value given to shadekit is out of range, of the wrong shape or not finite.

    The message names the value and what would be accepted.

    Examples
    --------
    >>> import shadekit as sk
    >>> try:
    ...     sk.Material(diffuse=-1)
    ... except sk.ValidationError as err:
    ...     print(err)
    Material diffuse must be a finite value >= 0 (a scalar or an RGB triple), got -1
    """


class MeshError(ShadekitError, ValueError):
    """A mesh cannot be used for the operation asked (no faces, no points, unreadable file...)."""


class RenderError(ShadekitError, RuntimeError):
    """VTK's offscreen rendering could not start or returned an unusable result."""
