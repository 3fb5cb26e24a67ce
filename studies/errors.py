"""The one error type of bad input: the entry point prints it as one line and exits with code 2."""


class InputError(Exception):
    """Bad input (a spec, an option, a case `sph` refuses): one line saying what was expected."""
