from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="FeatureAttribute")


@_attrs_define
class FeatureAttribute:
    """One attribute of a feature vocabulary.

    Attributes:
        name (str): The attribute, e.g. `color`; non-empty and unique in the vocabulary.
        values (list[str] | Unset): Values the learner expects, in order (optional; documentation only: the network
            compares values, so any value works).
    """

    name: str
    values: list[str] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        values: list[str] | Unset = UNSET
        if not isinstance(self.values, Unset):
            values = self.values

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
            }
        )
        if values is not UNSET:
            field_dict["values"] = values

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        values = cast(list[str], d.pop("values", UNSET))

        feature_attribute = cls(
            name=name,
            values=values,
        )

        return feature_attribute
