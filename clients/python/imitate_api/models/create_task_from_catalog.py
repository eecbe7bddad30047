from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="CreateTaskFromCatalog")


@_attrs_define
class CreateTaskFromCatalog:
    """A catalog task.

    Attributes:
        catalog_id (str): The id of a built-in catalog instance.
        task (None | Unset):
    """

    catalog_id: str
    task: None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        catalog_id = self.catalog_id

        task = self.task

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "catalog_id": catalog_id,
            }
        )
        if task is not UNSET:
            field_dict["task"] = task

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        catalog_id = d.pop("catalog_id")

        task = d.pop("task", UNSET)

        create_task_from_catalog = cls(
            catalog_id=catalog_id,
            task=task,
        )

        return create_task_from_catalog
