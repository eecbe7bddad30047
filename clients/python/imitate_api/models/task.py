from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.task_kind import TaskKind
from ..models.task_set import TaskSet
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.environment import Environment
    from ..models.observation_with_links import ObservationWithLinks
    from ..models.observed_object import ObservedObject
    from ..models.reward_spec import RewardSpec


T = TypeVar("T", bound="Task")


@_attrs_define
class Task:
    """A task: demonstration, the imitator's environment and the reward rule.

    Attributes:
        id (str): The instance's id, e.g. `trash-cotton`.
        set_ (TaskSet): The catalog set of a task; `custom` for a client's own.
        kind (TaskKind): The kind of task; `custom` for a client's own.
        demonstration (list[list[ObservedObject] | ObservationWithLinks]): The observed states the imitator is shown, in
            order.
        environment (Environment): An environment: its objects and its start.
        reward (RewardSpec): A task's reward function.
        case (int | Unset): For evaluation instances: the case (1–3) they test; absent otherwise.
    """

    id: str
    set_: TaskSet
    kind: TaskKind
    demonstration: list[list[ObservedObject] | ObservationWithLinks]
    environment: Environment
    reward: RewardSpec
    case: int | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        set_ = self.set_.value

        kind = self.kind.value

        demonstration = []
        for demonstration_item_data in self.demonstration:
            demonstration_item: dict[str, Any] | list[dict[str, Any]]
            if isinstance(demonstration_item_data, list):
                demonstration_item = []
                for componentsschemas_observed_objects_item_data in demonstration_item_data:
                    componentsschemas_observed_objects_item = componentsschemas_observed_objects_item_data.to_dict()
                    demonstration_item.append(componentsschemas_observed_objects_item)

            else:
                demonstration_item = demonstration_item_data.to_dict()

            demonstration.append(demonstration_item)

        environment = self.environment.to_dict()

        reward = self.reward.to_dict()

        case = self.case

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "set": set_,
                "kind": kind,
                "demonstration": demonstration,
                "environment": environment,
                "reward": reward,
            }
        )
        if case is not UNSET:
            field_dict["case"] = case

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.environment import Environment  # noqa: PLC0415
        from ..models.observation_with_links import ObservationWithLinks  # noqa: PLC0415
        from ..models.observed_object import ObservedObject  # noqa: PLC0415
        from ..models.reward_spec import RewardSpec  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        set_ = TaskSet(d.pop("set"))

        kind = TaskKind(d.pop("kind"))

        demonstration = []
        _demonstration = d.pop("demonstration")
        for demonstration_item_data in _demonstration:

            def _parse_demonstration_item(data: object) -> list[ObservedObject] | ObservationWithLinks:
                try:
                    if not isinstance(data, list):
                        raise TypeError()
                    componentsschemas_observation_type_0 = []
                    _componentsschemas_observation_type_0 = data
                    for componentsschemas_observed_objects_item_data in _componentsschemas_observation_type_0:
                        componentsschemas_observed_objects_item = ObservedObject.from_dict(
                            componentsschemas_observed_objects_item_data
                        )

                        componentsschemas_observation_type_0.append(componentsschemas_observed_objects_item)

                    return componentsschemas_observation_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_observation_type_1 = ObservationWithLinks.from_dict(data)

                return componentsschemas_observation_type_1

            demonstration_item = _parse_demonstration_item(demonstration_item_data)

            demonstration.append(demonstration_item)

        environment = Environment.from_dict(d.pop("environment"))

        reward = RewardSpec.from_dict(d.pop("reward"))

        case = d.pop("case", UNSET)

        task = cls(
            id=id,
            set_=set_,
            kind=kind,
            demonstration=demonstration,
            environment=environment,
            reward=reward,
            case=case,
        )

        task.additional_properties = d
        return task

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
