from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.object_spec import ObjectSpec
    from ..models.start_spec import StartSpec


T = TypeVar("T", bound="Environment")


@_attrs_define
class Environment:
    """An environment: its objects and its start.

    Attributes:
        objects (list[ObjectSpec]):
        start (StartSpec | Unset): Where things are at the start; omitted fields are absent.
    """

    objects: list[ObjectSpec]
    start: StartSpec | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        start: dict[str, Any] | Unset = UNSET
        if not isinstance(self.start, Unset):
            start = self.start.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
            }
        )
        if start is not UNSET:
            field_dict["start"] = start

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.object_spec import ObjectSpec  # noqa: PLC0415
        from ..models.start_spec import StartSpec  # noqa: PLC0415

        d = dict(src_dict)
        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = ObjectSpec.from_dict(objects_item_data)

            objects.append(objects_item)

        _start = d.pop("start", UNSET)
        start: StartSpec | Unset
        if isinstance(_start, Unset):
            start = UNSET
        else:
            start = StartSpec.from_dict(_start)

        environment = cls(
            objects=objects,
            start=start,
        )

        return environment
