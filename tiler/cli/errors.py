"""Errors the command line reports as one line and exit code 2."""

from __future__ import annotations


class CliError(Exception):
    """A user-facing error: bad option, unreadable input, unwritable output, no GL driver."""
