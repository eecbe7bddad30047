from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.agent_spec import AgentSpec
    from ..models.counters import Counters
    from ..models.learning_config import LearningConfig


T = TypeVar("T", bound="Learner")


@_attrs_define
class Learner:
    """A learner.

    Attributes:
        id (int): Its id.
        name (str): Its name.
        agent (AgentSpec): An agent's actions (of its domain) and their costs, e.g. `{"actions": {"move": 6, "grab": 5,
            "drop": 5}}`.
        config (LearningConfig): A learner's hyper-parameters, as stored.
        seed (int): Its seed.
        network_version (int): The current network version.
        counters (Counters): Table 4.1's counters.
        explorations (int): Exploratory episodes handed out so far.
        created_at (int): Milliseconds since the Unix epoch.
        domain_id (int): Its domain's id (0: the built-in household).
        domain_name (str): Its domain's name, for people.
    """

    id: int
    name: str
    agent: AgentSpec
    config: LearningConfig
    seed: int
    network_version: int
    counters: Counters
    explorations: int
    created_at: int
    domain_id: int
    domain_name: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        name = self.name

        agent = self.agent.to_dict()

        config = self.config.to_dict()

        seed = self.seed

        network_version = self.network_version

        counters = self.counters.to_dict()

        explorations = self.explorations

        created_at = self.created_at

        domain_id = self.domain_id

        domain_name = self.domain_name

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "agent": agent,
                "config": config,
                "seed": seed,
                "network_version": network_version,
                "counters": counters,
                "explorations": explorations,
                "created_at": created_at,
                "domain_id": domain_id,
                "domain_name": domain_name,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.agent_spec import AgentSpec  # noqa: PLC0415
        from ..models.counters import Counters  # noqa: PLC0415
        from ..models.learning_config import LearningConfig  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        name = d.pop("name")

        agent = AgentSpec.from_dict(d.pop("agent"))

        config = LearningConfig.from_dict(d.pop("config"))

        seed = d.pop("seed")

        network_version = d.pop("network_version")

        counters = Counters.from_dict(d.pop("counters"))

        explorations = d.pop("explorations")

        created_at = d.pop("created_at")

        domain_id = d.pop("domain_id")

        domain_name = d.pop("domain_name")

        learner = cls(
            id=id,
            name=name,
            agent=agent,
            config=config,
            seed=seed,
            network_version=network_version,
            counters=counters,
            explorations=explorations,
            created_at=created_at,
            domain_id=domain_id,
            domain_name=domain_name,
        )

        learner.additional_properties = d
        return learner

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
