from enum import StrEnum


class TrashCleaningRuleKind(StrEnum):
    TRASH_CLEANING = "trash-cleaning"

    def __str__(self) -> str:
        return str(self.value)
