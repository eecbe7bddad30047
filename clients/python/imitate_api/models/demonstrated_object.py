from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.features import Features


T = TypeVar("T", bound="DemonstratedObject")


@_attrs_define
class DemonstratedObject:
    """
    Attributes:
        name (str): The object's name.
        features (Features): What an object looks like: attribute → value, e.g. `{"color": "RED", "texture": "WOOD"}`.
    """

    name: str
    features: Features

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        features = self.features.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "features": features,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.features import Features  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        features = Features.from_dict(d.pop("features"))

        demonstrated_object = cls(
            name=name,
            features=features,
        )

        return demonstrated_object
