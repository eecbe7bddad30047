from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GrabAction")


@_attrs_define
class GrabAction:
    """
    Attributes:
        grab (str): The object.
    """

    grab: str

    def to_dict(self) -> dict[str, Any]:
        grab = self.grab

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "grab": grab,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        grab = d.pop("grab")

        grab_action = cls(
            grab=grab,
        )

        return grab_action
