from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.network_version_stats import NetworkVersionStats


T = TypeVar("T", bound="NetworkVersion")


@_attrs_define
class NetworkVersion:
    """One network version of a learner.

    Attributes:
        version (int): The version number.
        parent_version (int | None): The version it was retrained from.
        job_id (int | None): The retraining job that wrote it.
        stats (NetworkVersionStats): Training statistics.
        created_at (int): Milliseconds since the Unix epoch.
    """

    version: int
    parent_version: int | None
    job_id: int | None
    stats: NetworkVersionStats
    created_at: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        version = self.version

        parent_version: int | None
        parent_version = self.parent_version

        job_id: int | None
        job_id = self.job_id

        stats = self.stats.to_dict()

        created_at = self.created_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "version": version,
                "parent_version": parent_version,
                "job_id": job_id,
                "stats": stats,
                "created_at": created_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.network_version_stats import NetworkVersionStats  # noqa: PLC0415

        d = dict(src_dict)
        version = d.pop("version")

        def _parse_parent_version(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        parent_version = _parse_parent_version(d.pop("parent_version"))

        def _parse_job_id(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        job_id = _parse_job_id(d.pop("job_id"))

        stats = NetworkVersionStats.from_dict(d.pop("stats"))

        created_at = d.pop("created_at")

        network_version = cls(
            version=version,
            parent_version=parent_version,
            job_id=job_id,
            stats=stats,
            created_at=created_at,
        )

        network_version.additional_properties = d
        return network_version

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
