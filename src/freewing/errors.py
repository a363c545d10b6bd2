"""Exception hierarchy of freewing: catch `FreewingError` to catch everything the toolkit raises."""


class FreewingError(Exception):
    """Base class of all freewing errors."""


class ConfigError(FreewingError, ValueError):
    """Invalid aircraft/configuration input: one-line message naming the file, field and value."""
