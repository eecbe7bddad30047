from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.learning_config_input_encoding_kind import LearningConfigInputEncodingKind
from ..types import UNSET, Unset

T = TypeVar("T", bound="LearningConfigInputEncoding")


@_attrs_define
class LearningConfigInputEncoding:
    """What the network's input counts. It compares the objects of the two sides attribute by attribute (never by name),
    and counts the comparisons in bins, each told apart up to `cap`.

        Attributes:
            kind (LearningConfigInputEncodingKind | Unset): Which comparisons are counted: the pairs of the best assignment
                of objects by agreement (`assigned`: unsettled pairs by where they started, settled pairs that did not start
                alike, objects left over, twins within a side), or every agreeing pair across and within the sides (`pooled`).
                Default: LearningConfigInputEncodingKind.ASSIGNED.
            cap (int | Unset): How far each bin's count is told apart; counts above it read as it. Default: 3.
    """

    kind: LearningConfigInputEncodingKind | Unset = LearningConfigInputEncodingKind.ASSIGNED
    cap: int | Unset = 3

    def to_dict(self) -> dict[str, Any]:
        kind: str | Unset = UNSET
        if not isinstance(self.kind, Unset):
            kind = self.kind.value

        cap = self.cap

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if kind is not UNSET:
            field_dict["kind"] = kind
        if cap is not UNSET:
            field_dict["cap"] = cap

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        _kind = d.pop("kind", UNSET)
        kind: LearningConfigInputEncodingKind | Unset
        if isinstance(_kind, Unset):
            kind = UNSET
        else:
            kind = LearningConfigInputEncodingKind(_kind)

        cap = d.pop("cap", UNSET)

        learning_config_input_encoding = cls(
            kind=kind,
            cap=cap,
        )

        return learning_config_input_encoding
