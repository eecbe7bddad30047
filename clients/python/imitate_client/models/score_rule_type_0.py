from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.score_rule_type_0_rule import ScoreRuleType0Rule

T = TypeVar("T", bound="ScoreRuleType0")


@_attrs_define
class ScoreRuleType0:
    """
    Attributes:
        rule (ScoreRuleType0Rule):
        per_state (float): Credit per observed state reached. A finite number from −1,000,000 to 1,000,000.
    """

    rule: ScoreRuleType0Rule
    per_state: float

    def to_dict(self) -> dict[str, Any]:
        rule = self.rule.value

        per_state = self.per_state

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "rule": rule,
                "per_state": per_state,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rule = ScoreRuleType0Rule(d.pop("rule"))

        per_state = d.pop("per_state")

        score_rule_type_0 = cls(
            rule=rule,
            per_state=per_state,
        )

        return score_rule_type_0
