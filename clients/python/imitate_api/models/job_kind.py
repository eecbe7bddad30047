from enum import StrEnum


class JobKind(StrEnum):
    DERIVATION = "derivation"
    PRACTICE = "practice"
    RETRAINING = "retraining"

    def __str__(self) -> str:
        return str(self.value)
