from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.task_spec import TaskSpec


T = TypeVar("T", bound="CreateTaskFromSpec")


@_attrs_define
class CreateTaskFromSpec:
    """A task of the client's.

    Attributes:
        task (TaskSpec): A client's task, in the file form `imitate plan --task-file` reads. Beyond this shape the
            server checks that names refer to objects that exist and that the task is within its limits (64 observed states,
            8 objects), and answers 422 otherwise.
        catalog_id (None | Unset):
    """

    task: TaskSpec
    catalog_id: None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        task = self.task.to_dict()

        catalog_id = self.catalog_id

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "task": task,
            }
        )
        if catalog_id is not UNSET:
            field_dict["catalog_id"] = catalog_id

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.task_spec import TaskSpec  # noqa: PLC0415

        d = dict(src_dict)
        task = TaskSpec.from_dict(d.pop("task"))

        catalog_id = d.pop("catalog_id", UNSET)

        create_task_from_spec = cls(
            task=task,
            catalog_id=catalog_id,
        )

        return create_task_from_spec
