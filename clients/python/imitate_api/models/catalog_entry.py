from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.task_kind import TaskKind
from ..models.task_set import TaskSet
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.object_spec import ObjectSpec


T = TypeVar("T", bound="CatalogEntry")


@_attrs_define
class CatalogEntry:
    """One catalog instance, summarised.

    Attributes:
        id (str): The catalog id.
        set_ (TaskSet): The catalog set of a task; `custom` for a client's own.
        kind (TaskKind): The kind of task; `custom` for a client's own.
        objects (list[ObjectSpec]): The imitator's objects.
        demonstration_length (int): Observed states in the demonstration.
        case (int | Unset): For evaluation instances: the case they test; absent otherwise.
    """

    id: str
    set_: TaskSet
    kind: TaskKind
    objects: list[ObjectSpec]
    demonstration_length: int
    case: int | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        set_ = self.set_.value

        kind = self.kind.value

        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        demonstration_length = self.demonstration_length

        case = self.case

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "set": set_,
                "kind": kind,
                "objects": objects,
                "demonstration_length": demonstration_length,
            }
        )
        if case is not UNSET:
            field_dict["case"] = case

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.object_spec import ObjectSpec  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        set_ = TaskSet(d.pop("set"))

        kind = TaskKind(d.pop("kind"))

        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = ObjectSpec.from_dict(objects_item_data)

            objects.append(objects_item)

        demonstration_length = d.pop("demonstration_length")

        case = d.pop("case", UNSET)

        catalog_entry = cls(
            id=id,
            set_=set_,
            kind=kind,
            objects=objects,
            demonstration_length=demonstration_length,
            case=case,
        )

        catalog_entry.additional_properties = d
        return catalog_entry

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
