from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.state_match_rule_kind import StateMatchRuleKind

T = TypeVar("T", bound="StateMatchRule")


@_attrs_define
class StateMatchRule:
    """
    Attributes:
        rule (StateMatchRuleKind):
        per_state (float): Credit per observed state reached. A finite number from −1,000,000 to 1,000,000.
    """

    rule: StateMatchRuleKind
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
        rule = StateMatchRuleKind(d.pop("rule"))

        per_state = d.pop("per_state")

        state_match_rule = cls(
            rule=rule,
            per_state=per_state,
        )

        return state_match_rule
