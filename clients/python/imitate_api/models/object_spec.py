from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.features import Features


T = TypeVar("T", bound="ObjectSpec")


@_attrs_define
class ObjectSpec:
    """One object of an environment. Its kind is written `mobility` (as the server writes it, and household task files
    always have) or `kind`: exactly one of the two.

        Attributes:
            name (str): The object's name in its environment: a label the actions and reward rules use, never compared with
                the demonstration's names.
            features (Features): What an object looks like: attribute → value, e.g. `{"color": "RED", "texture": "WOOD"}`.
            mobility (str | Unset): The object's kind in its domain: the household's are `fixed`, `carriable` and
                `disposal`; another domain's are those its file declares as observed.
            kind (str | Unset): The object's kind in its domain: the household's are `fixed`, `carriable` and `disposal`;
                another domain's are those its file declares as observed.
    """

    name: str
    features: Features
    mobility: str | Unset = UNSET
    kind: str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        features = self.features.to_dict()

        mobility = self.mobility

        kind = self.kind

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "features": features,
            }
        )
        if mobility is not UNSET:
            field_dict["mobility"] = mobility
        if kind is not UNSET:
            field_dict["kind"] = kind

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.features import Features  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        features = Features.from_dict(d.pop("features"))

        mobility = d.pop("mobility", UNSET)

        kind = d.pop("kind", UNSET)

        object_spec = cls(
            name=name,
            features=features,
            mobility=mobility,
            kind=kind,
        )

        object_spec.additional_properties = d
        return object_spec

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
