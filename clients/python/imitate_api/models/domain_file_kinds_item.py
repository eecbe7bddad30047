from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="DomainFileKindsItem")


@_attrs_define
class DomainFileKindsItem:
    """
    Attributes:
        name (str):
        observed (bool | Unset):  Default: True.
    """

    name: str
    observed: bool | Unset = True

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        observed = self.observed

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
            }
        )
        if observed is not UNSET:
            field_dict["observed"] = observed

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        observed = d.pop("observed", UNSET)

        domain_file_kinds_item = cls(
            name=name,
            observed=observed,
        )

        return domain_file_kinds_item
