from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="ActionCosts")


@_attrs_define
class ActionCosts:
    """Each action of its domain the agent has, with its cost: a finite number from 0 to 1000 (the report's imitator pays 5
    and 6). The household's actions are move, grab, drop and push; another domain's are those its file lists.

        Attributes:
            move (float | Unset):
            grab (float | Unset):
            drop (float | Unset):
            push (float | Unset):
    """

    move: float | Unset = UNSET
    grab: float | Unset = UNSET
    drop: float | Unset = UNSET
    push: float | Unset = UNSET
    additional_properties: dict[str, float] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        move = self.move

        grab = self.grab

        drop = self.drop

        push = self.push

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if move is not UNSET:
            field_dict["move"] = move
        if grab is not UNSET:
            field_dict["grab"] = grab
        if drop is not UNSET:
            field_dict["drop"] = drop
        if push is not UNSET:
            field_dict["push"] = push

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        move = d.pop("move", UNSET)

        grab = d.pop("grab", UNSET)

        drop = d.pop("drop", UNSET)

        push = d.pop("push", UNSET)

        action_costs = cls(
            move=move,
            grab=grab,
            drop=drop,
            push=push,
        )

        action_costs.additional_properties = d
        return action_costs

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> float:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: float) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
