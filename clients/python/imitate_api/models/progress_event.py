from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.progress_event_data import ProgressEventData


T = TypeVar("T", bound="ProgressEvent")


@_attrs_define
class ProgressEvent:
    """One derivation or retraining event.

    Attributes:
        at (int): Milliseconds since the Unix epoch.
        kind (str): What happened, e.g. `derivation` or `retraining`.
        data (ProgressEventData): The details.
    """

    at: int
    kind: str
    data: ProgressEventData
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        at = self.at

        kind = self.kind

        data = self.data.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "at": at,
                "kind": kind,
                "data": data,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.progress_event_data import ProgressEventData  # noqa: PLC0415

        d = dict(src_dict)
        at = d.pop("at")

        kind = d.pop("kind")

        data = ProgressEventData.from_dict(d.pop("data"))

        progress_event = cls(
            at=at,
            kind=kind,
            data=data,
        )

        progress_event.additional_properties = d
        return progress_event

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
