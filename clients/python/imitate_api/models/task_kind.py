from enum import StrEnum


class TaskKind(StrEnum):
    CUSTOM = "custom"
    DOUBLE_TRASH_CLEANING = "double-trash-cleaning"
    DROP = "drop"
    FUTON_MATCH = "futon-match"
    GRAB = "grab"
    MOVE = "move"
    PUSH = "push"
    TOY_COLLECTION = "toy-collection"
    TRASH_CLEANING = "trash-cleaning"
    TWO_SOFA_FUTON_MATCH = "two-sofa-futon-match"

    def __str__(self) -> str:
        return str(self.value)
