from enum import StrEnum


class StateMatchRuleKind(StrEnum):
    STATE_MATCH = "state-match"

    def __str__(self) -> str:
        return str(self.value)
