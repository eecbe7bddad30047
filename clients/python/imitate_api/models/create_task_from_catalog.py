from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="CreateTaskFromCatalog")


@_attrs_define
class CreateTaskFromCatalog:
    """A catalog task.

    Attributes:
        catalog_id (str): The id of a built-in catalog instance.
        task (None | Unset):
        domain (Literal[0] | None | Unset): Catalog tasks are the household's: absent, null or 0.
    """

    catalog_id: str
    task: None | Unset = UNSET
    domain: Literal[0] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        catalog_id = self.catalog_id

        task = self.task

        domain: Literal[0] | None | Unset
        if isinstance(self.domain, Unset):
            domain = UNSET
        else:
            domain = self.domain

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "catalog_id": catalog_id,
            }
        )
        if task is not UNSET:
            field_dict["task"] = task
        if domain is not UNSET:
            field_dict["domain"] = domain

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        catalog_id = d.pop("catalog_id")

        task = d.pop("task", UNSET)

        def _parse_domain(data: object) -> Literal[0] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            domain_type_0 = cast(Literal[0], data)
            if domain_type_0 != 0:
                raise ValueError(f"domain_type_0 must match const 0, got '{domain_type_0}'")
            return domain_type_0
            return cast(Literal[0] | None | Unset, data)

        domain = _parse_domain(d.pop("domain", UNSET))

        create_task_from_catalog = cls(
            catalog_id=catalog_id,
            task=task,
            domain=domain,
        )

        return create_task_from_catalog
