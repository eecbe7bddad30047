from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.start_spec_beside import StartSpecBeside


T = TypeVar("T", bound="StartSpec")


@_attrs_define
class StartSpec:
    """Where things are at the start; omitted fields are absent.

    Attributes:
        agent_next_to (None | str | Unset): The object the agent starts next to; absent: next to nothing.
        holding (None | str | Unset): The object the agent starts holding.
        beside (StartSpecBeside | Unset): Carriable objects that start at another object's place: object → the one it is
            beside.
        facts (list[list[str]] | Unset): In a domain other than the household, the facts that hold at the start, each a
            predicate and its arguments (objects or constants by name), e.g. `["on", "Cup", "Table"]`. The household's start
            is written with the other fields.
    """

    agent_next_to: None | str | Unset = UNSET
    holding: None | str | Unset = UNSET
    beside: StartSpecBeside | Unset = UNSET
    facts: list[list[str]] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        agent_next_to: None | str | Unset
        if isinstance(self.agent_next_to, Unset):
            agent_next_to = UNSET
        else:
            agent_next_to = self.agent_next_to

        holding: None | str | Unset
        if isinstance(self.holding, Unset):
            holding = UNSET
        else:
            holding = self.holding

        beside: dict[str, Any] | Unset = UNSET
        if not isinstance(self.beside, Unset):
            beside = self.beside.to_dict()

        facts: list[list[str]] | Unset = UNSET
        if not isinstance(self.facts, Unset):
            facts = []
            for facts_item_data in self.facts:
                facts_item = facts_item_data

                facts.append(facts_item)

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if agent_next_to is not UNSET:
            field_dict["agent_next_to"] = agent_next_to
        if holding is not UNSET:
            field_dict["holding"] = holding
        if beside is not UNSET:
            field_dict["beside"] = beside
        if facts is not UNSET:
            field_dict["facts"] = facts

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.start_spec_beside import StartSpecBeside  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_agent_next_to(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        agent_next_to = _parse_agent_next_to(d.pop("agent_next_to", UNSET))

        def _parse_holding(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        holding = _parse_holding(d.pop("holding", UNSET))

        _beside = d.pop("beside", UNSET)
        beside: StartSpecBeside | Unset
        if isinstance(_beside, Unset):
            beside = UNSET
        else:
            beside = StartSpecBeside.from_dict(_beside)

        _facts = d.pop("facts", UNSET)
        facts: list[list[str]] | Unset = UNSET
        if _facts is not UNSET:
            facts = []
            for facts_item_data in _facts:
                facts_item = cast(list[str], facts_item_data)

                facts.append(facts_item)

        start_spec = cls(
            agent_next_to=agent_next_to,
            holding=holding,
            beside=beside,
            facts=facts,
        )

        return start_spec
