from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file_condition import DomainFileCondition


T = TypeVar("T", bound="DomainFileAgentRelationRulesItem")


@_attrs_define
class DomainFileAgentRelationRulesItem:
    """
    Attributes:
        value (str):
        when (list[DomainFileCondition] | Unset):
    """

    value: str
    when: list[DomainFileCondition] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        value = self.value

        when: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.when, Unset):
            when = []
            for when_item_data in self.when:
                when_item = when_item_data.to_dict()
                when.append(when_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "value": value,
            }
        )
        if when is not UNSET:
            field_dict["when"] = when

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_condition import DomainFileCondition  # noqa: PLC0415

        d = dict(src_dict)
        value = d.pop("value")

        _when = d.pop("when", UNSET)
        when: list[DomainFileCondition] | Unset = UNSET
        if _when is not UNSET:
            when = []
            for when_item_data in _when:
                when_item = DomainFileCondition.from_dict(when_item_data)

                when.append(when_item)

        domain_file_agent_relation_rules_item = cls(
            value=value,
            when=when,
        )

        return domain_file_agent_relation_rules_item
