from enum import StrEnum


class NetworkDocumentModelKind(StrEnum):
    MLP = "mlp"
    RBF = "rbf"

    def __str__(self) -> str:
        return str(self.value)
