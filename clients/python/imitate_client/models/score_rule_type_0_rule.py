from enum import StrEnum


class ScoreRuleType0Rule(StrEnum):
    STATE_MATCH = "state-match"

    def __str__(self) -> str:
        return str(self.value)
