from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.learning_config_encoding_kind import LearningConfigEncodingKind

T = TypeVar("T", bound="LearningConfigEncoding")


@_attrs_define
class LearningConfigEncoding:
    """What the network's input counts. It compares the objects of the two sides attribute by attribute (never by name),
    and counts the comparisons in bins, each told apart up to `cap`.

        Attributes:
            kind (LearningConfigEncodingKind): Which comparisons are counted: the pairs of the best assignment of objects by
                agreement (`assigned`: unsettled pairs by where they started, settled pairs that did not start alike, objects
                left over, twins within a side), or every agreeing pair across and within the sides (`pooled`).
            cap (int): How far each bin's count is told apart; counts above it read as it.
    """

    kind: LearningConfigEncodingKind
    cap: int

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        cap = self.cap

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "cap": cap,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = LearningConfigEncodingKind(d.pop("kind"))

        cap = d.pop("cap")

        learning_config_encoding = cls(
            kind=kind,
            cap=cap,
        )

        return learning_config_encoding
