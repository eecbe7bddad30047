from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.domain_file_agent_relation_rules_item import DomainFileAgentRelationRulesItem


T = TypeVar("T", bound="DomainFileAgentRelation")


@_attrs_define
class DomainFileAgentRelation:
    """
    Attributes:
        values (list[str]):
        rules (list[DomainFileAgentRelationRulesItem]):
    """

    values: list[str]
    rules: list[DomainFileAgentRelationRulesItem]

    def to_dict(self) -> dict[str, Any]:
        values = self.values

        rules = []
        for rules_item_data in self.rules:
            rules_item = rules_item_data.to_dict()
            rules.append(rules_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "values": values,
                "rules": rules,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_agent_relation_rules_item import DomainFileAgentRelationRulesItem  # noqa: PLC0415

        d = dict(src_dict)
        values = cast(list[str], d.pop("values"))

        rules = []
        _rules = d.pop("rules")
        for rules_item_data in _rules:
            rules_item = DomainFileAgentRelationRulesItem.from_dict(rules_item_data)

            rules.append(rules_item)

        domain_file_agent_relation = cls(
            values=values,
            rules=rules,
        )

        return domain_file_agent_relation
