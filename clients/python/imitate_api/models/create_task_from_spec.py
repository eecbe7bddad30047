from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file import DomainFile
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
        domain (DomainFile | int | None | Unset): The domain: a stored domain's id (`POST /v1/domains`; 0 is the
            household), or a domain file, stored if new (the same file again finds the stored row); the household if absent.
    """

    task: TaskSpec
    catalog_id: None | Unset = UNSET
    domain: DomainFile | int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.domain_file import DomainFile  # noqa: PLC0415

        task = self.task.to_dict()

        catalog_id = self.catalog_id

        domain: dict[str, Any] | int | None | Unset
        if isinstance(self.domain, Unset):
            domain = UNSET
        elif isinstance(self.domain, DomainFile):
            domain = self.domain.to_dict()
        else:
            domain = self.domain

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "task": task,
            }
        )
        if catalog_id is not UNSET:
            field_dict["catalog_id"] = catalog_id
        if domain is not UNSET:
            field_dict["domain"] = domain

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file import DomainFile  # noqa: PLC0415
        from ..models.task_spec import TaskSpec  # noqa: PLC0415

        d = dict(src_dict)
        task = TaskSpec.from_dict(d.pop("task"))

        catalog_id = d.pop("catalog_id", UNSET)

        def _parse_domain(data: object) -> DomainFile | int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                domain_type_1 = DomainFile.from_dict(data)

                return domain_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DomainFile | int | None | Unset, data)

        domain = _parse_domain(d.pop("domain", UNSET))

        create_task_from_spec = cls(
            task=task,
            catalog_id=catalog_id,
            domain=domain,
        )

        return create_task_from_spec
