from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.drop_action import DropAction

if TYPE_CHECKING:
    from ..models.domain_action import DomainAction
    from ..models.environment import Environment
    from ..models.grab_action import GrabAction
    from ..models.move_action import MoveAction
    from ..models.push_action import PushAction


T = TypeVar("T", bound="ScriptedDemonstration")


@_attrs_define
class ScriptedDemonstration:
    """
    Attributes:
        environment (Environment): An environment: its objects and its start.
        actions (list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]): The demonstrator's
            actions (PUSH allowed).
    """

    environment: Environment
    actions: list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]

    def to_dict(self) -> dict[str, Any]:
        from ..models.domain_action import DomainAction  # noqa: PLC0415
        from ..models.grab_action import GrabAction  # noqa: PLC0415
        from ..models.move_action import MoveAction  # noqa: PLC0415
        from ..models.push_action import PushAction  # noqa: PLC0415

        environment = self.environment.to_dict()

        actions = []
        for actions_item_data in self.actions:
            actions_item: dict[str, Any] | str
            if isinstance(actions_item_data, MoveAction):
                actions_item = actions_item_data.to_dict()
            elif isinstance(actions_item_data, GrabAction):
                actions_item = actions_item_data.to_dict()
            elif isinstance(actions_item_data, DropAction):
                actions_item = actions_item_data.value
            elif isinstance(actions_item_data, PushAction):
                actions_item = actions_item_data.to_dict()
            elif isinstance(actions_item_data, DomainAction):
                actions_item = actions_item_data.to_dict()
            else:
                actions_item = actions_item_data
            actions.append(actions_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "environment": environment,
                "actions": actions,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_action import DomainAction  # noqa: PLC0415
        from ..models.environment import Environment  # noqa: PLC0415
        from ..models.grab_action import GrabAction  # noqa: PLC0415
        from ..models.move_action import MoveAction  # noqa: PLC0415
        from ..models.push_action import PushAction  # noqa: PLC0415

        d = dict(src_dict)
        environment = Environment.from_dict(d.pop("environment"))

        actions = []
        _actions = d.pop("actions")
        for actions_item_data in _actions:

            def _parse_actions_item(
                data: object,
            ) -> DomainAction | DropAction | GrabAction | MoveAction | PushAction | str:
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    componentsschemas_named_action_type_0 = MoveAction.from_dict(data)

                    return componentsschemas_named_action_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    componentsschemas_named_action_type_1 = GrabAction.from_dict(data)

                    return componentsschemas_named_action_type_1
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, str):
                        raise TypeError()
                    componentsschemas_named_action_type_2 = DropAction(data)

                    return componentsschemas_named_action_type_2
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    componentsschemas_named_action_type_3 = PushAction.from_dict(data)

                    return componentsschemas_named_action_type_3
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    componentsschemas_named_action_type_4 = DomainAction.from_dict(data)

                    return componentsschemas_named_action_type_4
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                return cast(DomainAction | DropAction | GrabAction | MoveAction | PushAction | str, data)

            actions_item = _parse_actions_item(actions_item_data)

            actions.append(actions_item)

        scripted_demonstration = cls(
            environment=environment,
            actions=actions,
        )

        return scripted_demonstration
