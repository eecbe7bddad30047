from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.agent_spec import AgentSpec
    from ..models.domain_file import DomainFile


T = TypeVar("T", bound="Domain")


@_attrs_define
class Domain:
    """A domain: its id (0 is the built-in household), what it declares at a glance, and its file as checked (defaults
    written out).

        Attributes:
            id (int): Its id; 0 for the built-in household, which has no row.
            name (str): The domain's own name (two stored domains may share one: ids name them).
            description (str): What it is, for people.
            imitator (AgentSpec): An agent's actions (of its domain) and their costs, e.g. `{"actions": {"move": 6, "grab":
                5, "drop": 5}}`.
            demonstrator (AgentSpec): An agent's actions (of its domain) and their costs, e.g. `{"actions": {"move": 6,
                "grab": 5, "drop": 5}}`.
            observed_links (list[str]): The relations between two objects its observers see, which a learner of it compares
                (`config.links`).
            created_at (int): Milliseconds since the Unix epoch; 0 for the household.
            file (DomainFile): A domain of imitate: object kinds, constants, predicates, the agent relation and the actions
                of the imitator and the demonstrator (docs/domains.md). The schema checks the shape; `imitate domain check FILE`
                also checks names, arities, variables and costs.
    """

    id: int
    name: str
    description: str
    imitator: AgentSpec
    demonstrator: AgentSpec
    observed_links: list[str]
    created_at: int
    file: DomainFile
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        name = self.name

        description = self.description

        imitator = self.imitator.to_dict()

        demonstrator = self.demonstrator.to_dict()

        observed_links = self.observed_links

        created_at = self.created_at

        file = self.file.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "description": description,
                "imitator": imitator,
                "demonstrator": demonstrator,
                "observed_links": observed_links,
                "created_at": created_at,
                "file": file,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.agent_spec import AgentSpec  # noqa: PLC0415
        from ..models.domain_file import DomainFile  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        name = d.pop("name")

        description = d.pop("description")

        imitator = AgentSpec.from_dict(d.pop("imitator"))

        demonstrator = AgentSpec.from_dict(d.pop("demonstrator"))

        observed_links = cast(list[str], d.pop("observed_links"))

        created_at = d.pop("created_at")

        file = DomainFile.from_dict(d.pop("file"))

        domain = cls(
            id=id,
            name=name,
            description=description,
            imitator=imitator,
            demonstrator=demonstrator,
            observed_links=observed_links,
            created_at=created_at,
            file=file,
        )

        domain.additional_properties = d
        return domain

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
