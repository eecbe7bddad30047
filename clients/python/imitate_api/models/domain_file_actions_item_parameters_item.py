from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="DomainFileActionsItemParametersItem")


@_attrs_define
class DomainFileActionsItemParametersItem:
    """
    Attributes:
        name (str):
        kinds (list[str] | Unset):
    """

    name: str
    kinds: list[str] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        kinds: list[str] | Unset = UNSET
        if not isinstance(self.kinds, Unset):
            kinds = self.kinds

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
            }
        )
        if kinds is not UNSET:
            field_dict["kinds"] = kinds

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        kinds = cast(list[str], d.pop("kinds", UNSET))

        domain_file_actions_item_parameters_item = cls(
            name=name,
            kinds=kinds,
        )

        return domain_file_actions_item_parameters_item
