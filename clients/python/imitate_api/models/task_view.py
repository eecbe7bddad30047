from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.task import Task


T = TypeVar("T", bound="TaskView")


@_attrs_define
class TaskView:
    """A stored task.

    Attributes:
        id (int): The stored task's id.
        name (str): The task's own name.
        catalog_id (None | str): The catalog instance it came from, if any.
        demonstration_length (int): Observed states in the demonstration.
        n_objects (int): Objects in the environment.
        task (Task): A task: demonstration, the imitator's environment and the reward rule.
        created_at (int): Milliseconds since the Unix epoch.
        domain_id (int): Its domain's id (0: the built-in household).
        domain_name (str): Its domain's name, for people.
    """

    id: int
    name: str
    catalog_id: None | str
    demonstration_length: int
    n_objects: int
    task: Task
    created_at: int
    domain_id: int
    domain_name: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        name = self.name

        catalog_id: None | str
        catalog_id = self.catalog_id

        demonstration_length = self.demonstration_length

        n_objects = self.n_objects

        task = self.task.to_dict()

        created_at = self.created_at

        domain_id = self.domain_id

        domain_name = self.domain_name

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "catalog_id": catalog_id,
                "demonstration_length": demonstration_length,
                "n_objects": n_objects,
                "task": task,
                "created_at": created_at,
                "domain_id": domain_id,
                "domain_name": domain_name,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.task import Task  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        name = d.pop("name")

        def _parse_catalog_id(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        catalog_id = _parse_catalog_id(d.pop("catalog_id"))

        demonstration_length = d.pop("demonstration_length")

        n_objects = d.pop("n_objects")

        task = Task.from_dict(d.pop("task"))

        created_at = d.pop("created_at")

        domain_id = d.pop("domain_id")

        domain_name = d.pop("domain_name")

        task_view = cls(
            id=id,
            name=name,
            catalog_id=catalog_id,
            demonstration_length=demonstration_length,
            n_objects=n_objects,
            task=task,
            created_at=created_at,
            domain_id=domain_id,
            domain_name=domain_name,
        )

        task_view.additional_properties = d
        return task_view

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
