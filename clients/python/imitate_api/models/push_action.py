from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="PushAction")


@_attrs_define
class PushAction:
    """
    Attributes:
        push (list[str]): The object pushed and where it is pushed to.
    """

    push: list[str]

    def to_dict(self) -> dict[str, Any]:
        push = self.push

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "push": push,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        push = cast(list[str], d.pop("push"))

        push_action = cls(
            push=push,
        )

        return push_action
