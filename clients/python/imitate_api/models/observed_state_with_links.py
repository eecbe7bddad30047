from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.observed_state import ObservedState


T = TypeVar("T", bound="ObservedStateWithLinks")


@_attrs_define
class ObservedStateWithLinks:
    """An observed state in a domain that shows relations between objects: each present object's relation to the agent, and
    the links that hold between present objects.

        Attributes:
            relations (ObservedState): An observed state: present object → its relation to the agent.
            links (list[list[str]] | Unset): Each link: an observed relation of the domain and its two objects, by name,
                e.g. `["in", "Mug", "Cupboard"]`.
    """

    relations: ObservedState
    links: list[list[str]] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        relations = self.relations.to_dict()

        links: list[list[str]] | Unset = UNSET
        if not isinstance(self.links, Unset):
            links = []
            for links_item_data in self.links:
                links_item = links_item_data

                links.append(links_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "relations": relations,
            }
        )
        if links is not UNSET:
            field_dict["links"] = links

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_state import ObservedState  # noqa: PLC0415

        d = dict(src_dict)
        relations = ObservedState.from_dict(d.pop("relations"))

        _links = d.pop("links", UNSET)
        links: list[list[str]] | Unset = UNSET
        if _links is not UNSET:
            links = []
            for links_item_data in _links:
                links_item = cast(list[str], links_item_data)

                links.append(links_item)

        observed_state_with_links = cls(
            relations=relations,
            links=links,
        )

        return observed_state_with_links
