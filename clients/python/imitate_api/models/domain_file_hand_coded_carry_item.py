from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.domain_file_features import DomainFileFeatures


T = TypeVar("T", bound="DomainFileHandCodedCarryItem")


@_attrs_define
class DomainFileHandCodedCarryItem:
    """
    Attributes:
        place (DomainFileFeatures):
        subject (DomainFileFeatures):
        cost (float):
    """

    place: DomainFileFeatures
    subject: DomainFileFeatures
    cost: float

    def to_dict(self) -> dict[str, Any]:
        place = self.place.to_dict()

        subject = self.subject.to_dict()

        cost = self.cost

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "place": place,
                "subject": subject,
                "cost": cost,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_features import DomainFileFeatures  # noqa: PLC0415

        d = dict(src_dict)
        place = DomainFileFeatures.from_dict(d.pop("place"))

        subject = DomainFileFeatures.from_dict(d.pop("subject"))

        cost = d.pop("cost")

        domain_file_hand_coded_carry_item = cls(
            place=place,
            subject=subject,
            cost=cost,
        )

        return domain_file_hand_coded_carry_item
