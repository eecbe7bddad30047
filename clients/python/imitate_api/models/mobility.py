from enum import StrEnum


class Mobility(StrEnum):
    CARRIABLE = "carriable"
    DISPOSAL = "disposal"
    FIXED = "fixed"

    def __str__(self) -> str:
        return str(self.value)
