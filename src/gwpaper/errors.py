"""Exceptions shared by every module."""


class InputError(ValueError):
    """Bad user input (case file, config, CLI argument).

    The message names the field and the allowed range; the CLI prints it on one
    line and exits with status 2.
    """
