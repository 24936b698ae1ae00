"""Error hierarchy: every error kpdyn raises on purpose derives from `KpdynError`."""

__all__ = ["KpdynError", "InvalidInputError", "LayoutFileError", "CertificateFileError"]


class KpdynError(Exception):
    """Base class of kpdyn's own errors."""


class InvalidInputError(KpdynError, ValueError):
    """A problem field has a value kpdyn cannot accept; the message names field and value."""


class LayoutFileError(InvalidInputError):
    """A points file is unreadable or malformed; the message names the file and the line."""


class CertificateFileError(InvalidInputError):
    """A saved certificate is unreadable or malformed; the message names the file and the field."""
