from enum import StrEnum


class ToyCollectionRuleKind(StrEnum):
    TOY_COLLECTION = "toy-collection"

    def __str__(self) -> str:
        return str(self.value)
