from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.domain_file_features import DomainFileFeatures


T = TypeVar("T", bound="DomainFileHandCodedWildcardsItem")


@_attrs_define
class DomainFileHandCodedWildcardsItem:
    """
    Attributes:
        when_present (DomainFileFeatures):
        subject (DomainFileFeatures):
        ignore (list[str]):
    """

    when_present: DomainFileFeatures
    subject: DomainFileFeatures
    ignore: list[str]

    def to_dict(self) -> dict[str, Any]:
        when_present = self.when_present.to_dict()

        subject = self.subject.to_dict()

        ignore = self.ignore

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "when_present": when_present,
                "subject": subject,
                "ignore": ignore,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_features import DomainFileFeatures  # noqa: PLC0415

        d = dict(src_dict)
        when_present = DomainFileFeatures.from_dict(d.pop("when_present"))

        subject = DomainFileFeatures.from_dict(d.pop("subject"))

        ignore = cast(list[str], d.pop("ignore"))

        domain_file_hand_coded_wildcards_item = cls(
            when_present=when_present,
            subject=subject,
            ignore=ignore,
        )

        return domain_file_hand_coded_wildcards_item
