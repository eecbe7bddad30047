from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="DomainFilePredicatesItem")


@_attrs_define
class DomainFilePredicatesItem:
    """
    Attributes:
        name (str):
        arity (int):
        doc (str | Unset):
        observed (bool | Unset):  Default: False.
    """

    name: str
    arity: int
    doc: str | Unset = UNSET
    observed: bool | Unset = False

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        arity = self.arity

        doc = self.doc

        observed = self.observed

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "arity": arity,
            }
        )
        if doc is not UNSET:
            field_dict["doc"] = doc
        if observed is not UNSET:
            field_dict["observed"] = observed

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        arity = d.pop("arity")

        doc = d.pop("doc", UNSET)

        observed = d.pop("observed", UNSET)

        domain_file_predicates_item = cls(
            name=name,
            arity=arity,
            doc=doc,
            observed=observed,
        )

        return domain_file_predicates_item
