from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.relation import Relation

if TYPE_CHECKING:
    from ..models.features import Features


T = TypeVar("T", bound="ObservedObject")


@_attrs_define
class ObservedObject:
    """One present object as seen.

    Attributes:
        name (str): The object's name on its own side (the demonstration's or the imitator's): a label, never compared
            across the sides.
        features (Features): What an object looks like: attribute → value, e.g. `{"color": "RED", "texture": "WOOD"}`.
        relation (Relation): How a present object relates to the agent.
    """

    name: str
    features: Features
    relation: Relation
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        features = self.features.to_dict()

        relation = self.relation.value

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "features": features,
                "relation": relation,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.features import Features  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        features = Features.from_dict(d.pop("features"))

        relation = Relation(d.pop("relation"))

        observed_object = cls(
            name=name,
            features=features,
            relation=relation,
        )

        observed_object.additional_properties = d
        return observed_object

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
