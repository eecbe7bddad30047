from enum import StrEnum


class DropAction(StrEnum):
    DROP = "drop"

    def __str__(self) -> str:
        return str(self.value)
