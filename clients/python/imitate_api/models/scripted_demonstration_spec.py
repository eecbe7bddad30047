from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.scripted_demonstration import ScriptedDemonstration


T = TypeVar("T", bound="ScriptedDemonstrationSpec")


@_attrs_define
class ScriptedDemonstrationSpec:
    """
    Attributes:
        scripted (ScriptedDemonstration):
    """

    scripted: ScriptedDemonstration

    def to_dict(self) -> dict[str, Any]:
        scripted = self.scripted.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "scripted": scripted,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.scripted_demonstration import ScriptedDemonstration  # noqa: PLC0415

        d = dict(src_dict)
        scripted = ScriptedDemonstration.from_dict(d.pop("scripted"))

        scripted_demonstration_spec = cls(
            scripted=scripted,
        )

        return scripted_demonstration_spec
