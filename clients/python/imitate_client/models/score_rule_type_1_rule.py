from enum import StrEnum


class ScoreRuleType1Rule(StrEnum):
    TRASH_CLEANING = "trash-cleaning"

    def __str__(self) -> str:
        return str(self.value)
