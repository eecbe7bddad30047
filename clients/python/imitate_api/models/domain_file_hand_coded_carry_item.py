from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file_features import DomainFileFeatures


T = TypeVar("T", bound="DomainFileHandCodedCarryItem")


@_attrs_define
class DomainFileHandCodedCarryItem:
    """
    Attributes:
        subject (DomainFileFeatures):
        cost (float):
        place (DomainFileFeatures | Unset):
    """

    subject: DomainFileFeatures
    cost: float
    place: DomainFileFeatures | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        subject = self.subject.to_dict()

        cost = self.cost

        place: dict[str, Any] | Unset = UNSET
        if not isinstance(self.place, Unset):
            place = self.place.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "subject": subject,
                "cost": cost,
            }
        )
        if place is not UNSET:
            field_dict["place"] = place

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_features import DomainFileFeatures  # noqa: PLC0415

        d = dict(src_dict)
        subject = DomainFileFeatures.from_dict(d.pop("subject"))

        cost = d.pop("cost")

        _place = d.pop("place", UNSET)
        place: DomainFileFeatures | Unset
        if isinstance(_place, Unset):
            place = UNSET
        else:
            place = DomainFileFeatures.from_dict(_place)

        domain_file_hand_coded_carry_item = cls(
            subject=subject,
            cost=cost,
            place=place,
        )

        return domain_file_hand_coded_carry_item
