from enum import StrEnum


class Relation(StrEnum):
    AWAY = "AWAY"
    HELD = "HELD"
    NEXT = "NEXT"

    def __str__(self) -> str:
        return str(self.value)
