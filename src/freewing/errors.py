"""Exception hierarchy of freewing: catch `FreewingError` to catch everything the toolkit raises."""

from __future__ import annotations


class FreewingError(Exception):
    """Base class of all freewing errors."""


class ConfigError(FreewingError, ValueError):
    """Invalid aircraft/configuration input: one-line message naming the file, field and value."""


class StoreError(FreewingError):
    """A stored folder (a campaign, a weather campaign, the reproduce cache or report set, an
    ``--out`` folder) that is refused: damaged, foreign, edited, full, or not a plain file where
    one belongs. The message names the folder, the file, what is wrong and the remedy; the same
    parts are attributes (``folder``, ``file``, ``problem``, ``remedy``). Exit code 2."""

    def __init__(self, folder, problem: str, remedy: str, file=None):
        self.folder, self.file, self.problem, self.remedy = folder, file, problem, remedy
        where = f"{file}" if file is not None else f"{folder}"
        inside = f" (in the folder {folder})" if file is not None else ""
        super().__init__(f"{where}: {problem}{inside}; {remedy}")
