from enum import StrEnum


class TaskSet(StrEnum):
    COMPLEX = "complex"
    CUSTOM = "custom"
    EVAL_COMPLEX = "eval-complex"
    EVAL_DECIDED = "eval-decided"
    EVAL_GENERALISE = "eval-generalise"
    EVAL_NEW = "eval-new"
    EVAL_SIMPLE = "eval-simple"
    SIMPLE = "simple"

    def __str__(self) -> str:
        return str(self.value)
