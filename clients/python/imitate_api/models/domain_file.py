from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file_actions_item import DomainFileActionsItem
    from ..models.domain_file_agent_relation import DomainFileAgentRelation
    from ..models.domain_file_constants_item import DomainFileConstantsItem
    from ..models.domain_file_hand_coded import DomainFileHandCoded
    from ..models.domain_file_kinds_item import DomainFileKindsItem
    from ..models.domain_file_predicates_item import DomainFilePredicatesItem


T = TypeVar("T", bound="DomainFile")


@_attrs_define
class DomainFile:
    """A domain of imitate: object kinds, constants, predicates, the agent relation and the actions of the imitator and the
    demonstrator (docs/domains.md). The schema checks the shape; `imitate domain check FILE` also checks names, arities,
    variables and costs.

        Attributes:
            domain (str):
            kinds (list[DomainFileKindsItem]):
            predicates (list[DomainFilePredicatesItem]):
            agent_relation (DomainFileAgentRelation):
            actions (list[DomainFileActionsItem]):
            imitator (list[str]):
            demonstrator (list[str]):
            description (str | Unset):
            constants (list[DomainFileConstantsItem] | Unset):
            hand_coded (DomainFileHandCoded | Unset): The rules of the domain's hand-coded baseline distance
                (docs/domains.md).
    """

    domain: str
    kinds: list[DomainFileKindsItem]
    predicates: list[DomainFilePredicatesItem]
    agent_relation: DomainFileAgentRelation
    actions: list[DomainFileActionsItem]
    imitator: list[str]
    demonstrator: list[str]
    description: str | Unset = UNSET
    constants: list[DomainFileConstantsItem] | Unset = UNSET
    hand_coded: DomainFileHandCoded | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        kinds = []
        for kinds_item_data in self.kinds:
            kinds_item = kinds_item_data.to_dict()
            kinds.append(kinds_item)

        predicates = []
        for predicates_item_data in self.predicates:
            predicates_item = predicates_item_data.to_dict()
            predicates.append(predicates_item)

        agent_relation = self.agent_relation.to_dict()

        actions = []
        for actions_item_data in self.actions:
            actions_item = actions_item_data.to_dict()
            actions.append(actions_item)

        imitator = self.imitator

        demonstrator = self.demonstrator

        description = self.description

        constants: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.constants, Unset):
            constants = []
            for constants_item_data in self.constants:
                constants_item = constants_item_data.to_dict()
                constants.append(constants_item)

        hand_coded: dict[str, Any] | Unset = UNSET
        if not isinstance(self.hand_coded, Unset):
            hand_coded = self.hand_coded.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "domain": domain,
                "kinds": kinds,
                "predicates": predicates,
                "agent_relation": agent_relation,
                "actions": actions,
                "imitator": imitator,
                "demonstrator": demonstrator,
            }
        )
        if description is not UNSET:
            field_dict["description"] = description
        if constants is not UNSET:
            field_dict["constants"] = constants
        if hand_coded is not UNSET:
            field_dict["hand_coded"] = hand_coded

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_actions_item import DomainFileActionsItem  # noqa: PLC0415
        from ..models.domain_file_agent_relation import DomainFileAgentRelation  # noqa: PLC0415
        from ..models.domain_file_constants_item import DomainFileConstantsItem  # noqa: PLC0415
        from ..models.domain_file_hand_coded import DomainFileHandCoded  # noqa: PLC0415
        from ..models.domain_file_kinds_item import DomainFileKindsItem  # noqa: PLC0415
        from ..models.domain_file_predicates_item import DomainFilePredicatesItem  # noqa: PLC0415

        d = dict(src_dict)
        domain = d.pop("domain")

        kinds = []
        _kinds = d.pop("kinds")
        for kinds_item_data in _kinds:
            kinds_item = DomainFileKindsItem.from_dict(kinds_item_data)

            kinds.append(kinds_item)

        predicates = []
        _predicates = d.pop("predicates")
        for predicates_item_data in _predicates:
            predicates_item = DomainFilePredicatesItem.from_dict(predicates_item_data)

            predicates.append(predicates_item)

        agent_relation = DomainFileAgentRelation.from_dict(d.pop("agent_relation"))

        actions = []
        _actions = d.pop("actions")
        for actions_item_data in _actions:
            actions_item = DomainFileActionsItem.from_dict(actions_item_data)

            actions.append(actions_item)

        imitator = cast(list[str], d.pop("imitator"))

        demonstrator = cast(list[str], d.pop("demonstrator"))

        description = d.pop("description", UNSET)

        _constants = d.pop("constants", UNSET)
        constants: list[DomainFileConstantsItem] | Unset = UNSET
        if _constants is not UNSET:
            constants = []
            for constants_item_data in _constants:
                constants_item = DomainFileConstantsItem.from_dict(constants_item_data)

                constants.append(constants_item)

        _hand_coded = d.pop("hand_coded", UNSET)
        hand_coded: DomainFileHandCoded | Unset
        if isinstance(_hand_coded, Unset):
            hand_coded = UNSET
        else:
            hand_coded = DomainFileHandCoded.from_dict(_hand_coded)

        domain_file = cls(
            domain=domain,
            kinds=kinds,
            predicates=predicates,
            agent_relation=agent_relation,
            actions=actions,
            imitator=imitator,
            demonstrator=demonstrator,
            description=description,
            constants=constants,
            hand_coded=hand_coded,
        )

        return domain_file
