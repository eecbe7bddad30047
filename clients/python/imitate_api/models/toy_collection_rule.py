from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.toy_collection_rule_kind import ToyCollectionRuleKind

T = TypeVar("T", bound="ToyCollectionRule")


@_attrs_define
class ToyCollectionRule:
    """
    Attributes:
        rule (ToyCollectionRuleKind):
        toy (str): The toy.
        corner (str): Where it belongs.
        full (float): Credit for the finished task. A finite number from −1,000,000 to 1,000,000.
    """

    rule: ToyCollectionRuleKind
    toy: str
    corner: str
    full: float

    def to_dict(self) -> dict[str, Any]:
        rule = self.rule.value

        toy = self.toy

        corner = self.corner

        full = self.full

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "rule": rule,
                "toy": toy,
                "corner": corner,
                "full": full,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rule = ToyCollectionRuleKind(d.pop("rule"))

        toy = d.pop("toy")

        corner = d.pop("corner")

        full = d.pop("full")

        toy_collection_rule = cls(
            rule=rule,
            toy=toy,
            corner=corner,
            full=full,
        )

        return toy_collection_rule
