from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.observed_object import ObservedObject


T = TypeVar("T", bound="ObservationWithLinks")


@_attrs_define
class ObservationWithLinks:
    """An observed state in a domain whose observers see relations between objects: the present objects, and the links
    between them.

        Attributes:
            objects (list[ObservedObject]):
            links (list[list[str]]): Each link: the relation's name and its two objects by name, e.g. `["in", "Mug",
                "Cupboard"]`.
    """

    objects: list[ObservedObject]
    links: list[list[str]]

    def to_dict(self) -> dict[str, Any]:
        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        links = []
        for links_item_data in self.links:
            links_item = links_item_data

            links.append(links_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
                "links": links,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_object import ObservedObject  # noqa: PLC0415

        d = dict(src_dict)
        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = ObservedObject.from_dict(objects_item_data)

            objects.append(objects_item)

        links = []
        _links = d.pop("links")
        for links_item_data in _links:
            links_item = cast(list[str], links_item_data)

            links.append(links_item)

        observation_with_links = cls(
            objects=objects,
            links=links,
        )

        return observation_with_links
