from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.trash_cleaning_rule_kind import TrashCleaningRuleKind

T = TypeVar("T", bound="TrashCleaningRule")


@_attrs_define
class TrashCleaningRule:
    """
    Attributes:
        rule (TrashCleaningRuleKind):
        trash (list[str]): The objects that are trash.
        bin_ (str): The disposal place.
        per_piece (float): Credit for each piece disposed of. A finite number from −1,000,000 to 1,000,000.
    """

    rule: TrashCleaningRuleKind
    trash: list[str]
    bin_: str
    per_piece: float

    def to_dict(self) -> dict[str, Any]:
        rule = self.rule.value

        trash = self.trash

        bin_ = self.bin_

        per_piece = self.per_piece

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "rule": rule,
                "trash": trash,
                "bin": bin_,
                "per_piece": per_piece,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rule = TrashCleaningRuleKind(d.pop("rule"))

        trash = cast(list[str], d.pop("trash"))

        bin_ = d.pop("bin")

        per_piece = d.pop("per_piece")

        trash_cleaning_rule = cls(
            rule=rule,
            trash=trash,
            bin_=bin_,
            per_piece=per_piece,
        )

        return trash_cleaning_rule
