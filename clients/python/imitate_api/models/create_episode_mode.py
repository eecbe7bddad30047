from enum import StrEnum


class CreateEpisodeMode(StrEnum):
    AUTO = "auto"
    EXPLOIT = "exploit"
    EXPLORE = "explore"

    def __str__(self) -> str:
        return str(self.value)
