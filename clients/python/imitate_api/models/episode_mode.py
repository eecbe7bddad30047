from enum import StrEnum


class EpisodeMode(StrEnum):
    EXPLOIT = "exploit"
    EXPLORE = "explore"

    def __str__(self) -> str:
        return str(self.value)
