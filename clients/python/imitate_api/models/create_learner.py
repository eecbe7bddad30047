from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.agent_spec import AgentSpec
    from ..models.domain_file import DomainFile
    from ..models.learning_config_input import LearningConfigInput


T = TypeVar("T", bound="CreateLearner")


@_attrs_define
class CreateLearner:
    """A request to create a learner.

    Attributes:
        name (None | str | Unset): A name for people (at most 200 bytes); `learner` if absent.
        agent (AgentSpec | None | Unset): Its actions (of its domain) and their costs; the domain's imitator at the
            domain's costs if absent (the household's: MOVE 6, GRAB 5, DROP 5).
        config (LearningConfigInput | None | Unset): Its hyper-parameters; omitted fields take the defaults.
        seed (int | None | Unset): The seed of the initial weights and of every exploratory search; 1 if absent.
        domain (DomainFile | int | None | Unset): The domain: a stored domain's id (`POST /v1/domains`; 0 is the
            household), or a domain file, stored if new (the same file again finds the stored row); the household if absent.
    """

    name: None | str | Unset = UNSET
    agent: AgentSpec | None | Unset = UNSET
    config: LearningConfigInput | None | Unset = UNSET
    seed: int | None | Unset = UNSET
    domain: DomainFile | int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.agent_spec import AgentSpec  # noqa: PLC0415
        from ..models.domain_file import DomainFile  # noqa: PLC0415
        from ..models.learning_config_input import LearningConfigInput  # noqa: PLC0415

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        agent: dict[str, Any] | None | Unset
        if isinstance(self.agent, Unset):
            agent = UNSET
        elif isinstance(self.agent, AgentSpec):
            agent = self.agent.to_dict()
        else:
            agent = self.agent

        config: dict[str, Any] | None | Unset
        if isinstance(self.config, Unset):
            config = UNSET
        elif isinstance(self.config, LearningConfigInput):
            config = self.config.to_dict()
        else:
            config = self.config

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        domain: dict[str, Any] | int | None | Unset
        if isinstance(self.domain, Unset):
            domain = UNSET
        elif isinstance(self.domain, DomainFile):
            domain = self.domain.to_dict()
        else:
            domain = self.domain

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if name is not UNSET:
            field_dict["name"] = name
        if agent is not UNSET:
            field_dict["agent"] = agent
        if config is not UNSET:
            field_dict["config"] = config
        if seed is not UNSET:
            field_dict["seed"] = seed
        if domain is not UNSET:
            field_dict["domain"] = domain

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.agent_spec import AgentSpec  # noqa: PLC0415
        from ..models.domain_file import DomainFile  # noqa: PLC0415
        from ..models.learning_config_input import LearningConfigInput  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

        def _parse_agent(data: object) -> AgentSpec | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                agent_type_0 = AgentSpec.from_dict(data)

                return agent_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AgentSpec | None | Unset, data)

        agent = _parse_agent(d.pop("agent", UNSET))

        def _parse_config(data: object) -> LearningConfigInput | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                config_type_0 = LearningConfigInput.from_dict(data)

                return config_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LearningConfigInput | None | Unset, data)

        config = _parse_config(d.pop("config", UNSET))

        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))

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

        create_learner = cls(
            name=name,
            agent=agent,
            config=config,
            seed=seed,
            domain=domain,
        )

        return create_learner
