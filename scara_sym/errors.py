"""The errors scara-sym raises: one base class, each message says what, where and by how much."""
from __future__ import annotations


class ScaraSymError(Exception):
    """Base class of every error scara-sym raises on purpose."""


class RobotFileError(ScaraSymError, ValueError):
    """A robot file that cannot be read or breaks a rule (names the file, joint, field, value)."""


class RobotFileWarning(UserWarning):
    """A robot file that is valid but probably not what its author meant (e.g. an angle in degrees)."""


class DerivationError(ScaraSymError):
    """The derivation produced a result that failed its own checks; nothing was written."""


class GeneratedCodeError(ScaraSymError):
    """A generated folder that is missing, incomplete or out of sync with its robot file."""


class InputError(ScaraSymError, ValueError):
    """A numeric argument of the wrong shape, or with non-finite values."""


class UnreachableError(ScaraSymError, ValueError):
    """A pose no joint configuration within the limits reaches (names the limit and by how much)."""


class LimitError(ScaraSymError, ValueError):
    """A motion that needs more than a limit allows (joint speed, torque): names joint, sample and margin."""
