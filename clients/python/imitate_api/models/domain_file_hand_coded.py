from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file_hand_coded_carry_item import DomainFileHandCodedCarryItem
    from ..models.domain_file_hand_coded_wildcards_item import DomainFileHandCodedWildcardsItem


T = TypeVar("T", bound="DomainFileHandCoded")


@_attrs_define
class DomainFileHandCoded:
    """The rules of the domain's hand-coded baseline distance (docs/domains.md).

    Attributes:
        mismatch (float | Unset):
        wildcards (list[DomainFileHandCodedWildcardsItem] | Unset):
        carry (list[DomainFileHandCodedCarryItem] | Unset):
        feature_patterns (bool | Unset):
        shared_attributes (bool | Unset):
    """

    mismatch: float | Unset = UNSET
    wildcards: list[DomainFileHandCodedWildcardsItem] | Unset = UNSET
    carry: list[DomainFileHandCodedCarryItem] | Unset = UNSET
    feature_patterns: bool | Unset = UNSET
    shared_attributes: bool | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        mismatch = self.mismatch

        wildcards: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.wildcards, Unset):
            wildcards = []
            for wildcards_item_data in self.wildcards:
                wildcards_item = wildcards_item_data.to_dict()
                wildcards.append(wildcards_item)

        carry: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.carry, Unset):
            carry = []
            for carry_item_data in self.carry:
                carry_item = carry_item_data.to_dict()
                carry.append(carry_item)

        feature_patterns = self.feature_patterns

        shared_attributes = self.shared_attributes

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if mismatch is not UNSET:
            field_dict["mismatch"] = mismatch
        if wildcards is not UNSET:
            field_dict["wildcards"] = wildcards
        if carry is not UNSET:
            field_dict["carry"] = carry
        if feature_patterns is not UNSET:
            field_dict["feature_patterns"] = feature_patterns
        if shared_attributes is not UNSET:
            field_dict["shared_attributes"] = shared_attributes

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_hand_coded_carry_item import DomainFileHandCodedCarryItem  # noqa: PLC0415
        from ..models.domain_file_hand_coded_wildcards_item import DomainFileHandCodedWildcardsItem  # noqa: PLC0415

        d = dict(src_dict)
        mismatch = d.pop("mismatch", UNSET)

        _wildcards = d.pop("wildcards", UNSET)
        wildcards: list[DomainFileHandCodedWildcardsItem] | Unset = UNSET
        if _wildcards is not UNSET:
            wildcards = []
            for wildcards_item_data in _wildcards:
                wildcards_item = DomainFileHandCodedWildcardsItem.from_dict(wildcards_item_data)

                wildcards.append(wildcards_item)

        _carry = d.pop("carry", UNSET)
        carry: list[DomainFileHandCodedCarryItem] | Unset = UNSET
        if _carry is not UNSET:
            carry = []
            for carry_item_data in _carry:
                carry_item = DomainFileHandCodedCarryItem.from_dict(carry_item_data)

                carry.append(carry_item)

        feature_patterns = d.pop("feature_patterns", UNSET)

        shared_attributes = d.pop("shared_attributes", UNSET)

        domain_file_hand_coded = cls(
            mismatch=mismatch,
            wildcards=wildcards,
            carry=carry,
            feature_patterns=feature_patterns,
            shared_attributes=shared_attributes,
        )

        return domain_file_hand_coded
