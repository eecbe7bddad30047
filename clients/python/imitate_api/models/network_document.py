from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.network_document_model import NetworkDocumentModel
    from ..models.network_encoder import NetworkEncoder
    from ..models.network_stats import NetworkStats


T = TypeVar("T", bound="NetworkDocument")


@_attrs_define
class NetworkDocument:
    """A network file, as `imitate` saves and loads it.

    Attributes:
        encoding_version (int): The state-pair encoding version.
        encoder (NetworkEncoder | None): The pair encoder: vocabulary and object slots.
        model (NetworkDocumentModel): The model and its weights.
        stats (NetworkStats | None): Training statistics; null for an untrained network.
    """

    encoding_version: int
    encoder: NetworkEncoder | None
    model: NetworkDocumentModel
    stats: NetworkStats | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.network_encoder import NetworkEncoder  # noqa: PLC0415
        from ..models.network_stats import NetworkStats  # noqa: PLC0415

        encoding_version = self.encoding_version

        encoder: dict[str, Any] | None
        if isinstance(self.encoder, NetworkEncoder):
            encoder = self.encoder.to_dict()
        else:
            encoder = self.encoder

        model = self.model.to_dict()

        stats: dict[str, Any] | None
        if isinstance(self.stats, NetworkStats):
            stats = self.stats.to_dict()
        else:
            stats = self.stats

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "encoding_version": encoding_version,
                "encoder": encoder,
                "model": model,
                "stats": stats,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.network_document_model import NetworkDocumentModel  # noqa: PLC0415
        from ..models.network_encoder import NetworkEncoder  # noqa: PLC0415
        from ..models.network_stats import NetworkStats  # noqa: PLC0415

        d = dict(src_dict)
        encoding_version = d.pop("encoding_version")

        def _parse_encoder(data: object) -> NetworkEncoder | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                encoder_type_0 = NetworkEncoder.from_dict(data)

                return encoder_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(NetworkEncoder | None, data)

        encoder = _parse_encoder(d.pop("encoder"))

        model = NetworkDocumentModel.from_dict(d.pop("model"))

        def _parse_stats(data: object) -> NetworkStats | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                stats_type_0 = NetworkStats.from_dict(data)

                return stats_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(NetworkStats | None, data)

        stats = _parse_stats(d.pop("stats"))

        network_document = cls(
            encoding_version=encoding_version,
            encoder=encoder,
            model=model,
            stats=stats,
        )

        network_document.additional_properties = d
        return network_document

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
