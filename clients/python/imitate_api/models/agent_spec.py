from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.action_costs import ActionCosts


T = TypeVar("T", bound="AgentSpec")


@_attrs_define
class AgentSpec:
    """An agent's actions (of its domain) and their costs, e.g. `{"actions": {"move": 6, "grab": 5, "drop": 5}}`.

    Attributes:
        actions (ActionCosts): Each action of its domain the agent has, with its cost: a finite number from 0 to 1000
            (the report's imitator pays 5 and 6). The household's actions are move, grab, drop and push; another domain's
            are those its file lists.
    """

    actions: ActionCosts

    def to_dict(self) -> dict[str, Any]:
        actions = self.actions.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "actions": actions,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.action_costs import ActionCosts  # noqa: PLC0415

        d = dict(src_dict)
        actions = ActionCosts.from_dict(d.pop("actions"))

        agent_spec = cls(
            actions=actions,
        )

        return agent_spec
