from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.observed_demonstration import ObservedDemonstration


T = TypeVar("T", bound="ObservedDemonstrationSpec")


@_attrs_define
class ObservedDemonstrationSpec:
    """
    Attributes:
        observed (ObservedDemonstration):
    """

    observed: ObservedDemonstration

    def to_dict(self) -> dict[str, Any]:
        observed = self.observed.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "observed": observed,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_demonstration import ObservedDemonstration  # noqa: PLC0415

        d = dict(src_dict)
        observed = ObservedDemonstration.from_dict(d.pop("observed"))

        observed_demonstration_spec = cls(
            observed=observed,
        )

        return observed_demonstration_spec
