from enum import StrEnum


class LearningConfigInputEncodingKind(StrEnum):
    ASSIGNED = "assigned"
    POOLED = "pooled"

    def __str__(self) -> str:
        return str(self.value)
