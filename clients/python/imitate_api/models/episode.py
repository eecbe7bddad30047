from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.drop_action import DropAction
from ..models.episode_mode import EpisodeMode
from ..models.episode_status import EpisodeStatus

if TYPE_CHECKING:
    from ..models.domain_action import DomainAction
    from ..models.grab_action import GrabAction
    from ..models.move_action import MoveAction
    from ..models.push_action import PushAction


T = TypeVar("T", bound="Episode")


@_attrs_define
class Episode:
    """An episode: a policy handed out, and its reward once posted.

    Attributes:
        id (int): Its id.
        learner_id (int): The learner.
        task_id (int): The task.
        mode (EpisodeMode): How an episode was planned: greedy or on sampled distances.
        status (EpisodeStatus): Whether its reward was posted.
        network_version (int): The network version planned with.
        sigma (float): σ of exploration (0 for exploit).
        search_seed (int): The seed of the sampled distances (below 2^53): with the network version, σ and the learner's
            `observed_weight_spread`, it reproduces the search.
        policy (list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]): The policy to execute, in
            order.
        greedy_policy (list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]): The greedy policy
            at the time (equal to `policy` for exploit).
        total_cost (float): The policy's cost: action costs plus distances.
        nodes_expanded (int): Nodes A* expanded.
        reward (float | None): The reward, once posted.
        created_at (int): Milliseconds since the Unix epoch.
        rewarded_at (int | None): When its reward was posted (ms since the epoch).
        practice_job_id (int | None): The practice job that ran it, if any.
    """

    id: int
    learner_id: int
    task_id: int
    mode: EpisodeMode
    status: EpisodeStatus
    network_version: int
    sigma: float
    search_seed: int
    policy: list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]
    greedy_policy: list[DomainAction | DropAction | GrabAction | MoveAction | PushAction | str]
    total_cost: float
    nodes_expanded: int
    reward: float | None
    created_at: int
    rewarded_at: int | None
    practice_job_id: int | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.domain_action import DomainAction  # noqa: PLC0415
        from ..models.grab_action import GrabAction  # noqa: PLC0415
        from ..models.move_action import MoveAction  # noqa: PLC0415
        from ..models.push_action import PushAction  # noqa: PLC0415

        id = self.id

        learner_id = self.learner_id

        task_id = self.task_id

        mode = self.mode.value

        status = self.status.value

        network_version = self.network_version

        sigma = self.sigma

        search_seed = self.search_seed

        policy = []
        for policy_item_data in self.policy:
            policy_item: dict[str, Any] | str
            if isinstance(policy_item_data, MoveAction):
                policy_item = policy_item_data.to_dict()
            elif isinstance(policy_item_data, GrabAction):
                policy_item = policy_item_data.to_dict()
            elif isinstance(policy_item_data, DropAction):
                policy_item = policy_item_data.value
            elif isinstance(policy_item_data, PushAction):
                policy_item = policy_item_data.to_dict()
            elif isinstance(policy_item_data, DomainAction):
                policy_item = policy_item_data.to_dict()
            else:
                policy_item = policy_item_data
            policy.append(policy_item)

        greedy_policy = []
        for greedy_policy_item_data in self.greedy_policy:
            greedy_policy_item: dict[str, Any] | str
            if isinstance(greedy_policy_item_data, MoveAction):
                greedy_policy_item = greedy_policy_item_data.to_dict()
            elif isinstance(greedy_policy_item_data, GrabAction):
                greedy_policy_item = greedy_policy_item_data.to_dict()
            elif isinstance(greedy_policy_item_data, DropAction):
                greedy_policy_item = greedy_policy_item_data.value
            elif isinstance(greedy_policy_item_data, PushAction):
                greedy_policy_item = greedy_policy_item_data.to_dict()
            elif isinstance(greedy_policy_item_data, DomainAction):
                greedy_policy_item = greedy_policy_item_data.to_dict()
            else:
                greedy_policy_item = greedy_policy_item_data
            greedy_policy.append(greedy_policy_item)

        total_cost = self.total_cost

        nodes_expanded = self.nodes_expanded

        reward: float | None
        reward = self.reward

        created_at = self.created_at

        rewarded_at: int | None
        rewarded_at = self.rewarded_at

        practice_job_id: int | None
        practice_job_id = self.practice_job_id

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "learner_id": learner_id,
                "task_id": task_id,
                "mode": mode,
                "status": status,
                "network_version": network_version,
                "sigma": sigma,
                "search_seed": search_seed,
                "policy": policy,
                "greedy_policy": greedy_policy,
                "total_cost": total_cost,
                "nodes_expanded": nodes_expanded,
                "reward": reward,
                "created_at": created_at,
                "rewarded_at": rewarded_at,
                "practice_job_id": practice_job_id,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_action import DomainAction  # noqa: PLC0415
        from ..models.grab_action import GrabAction  # noqa: PLC0415
        from ..models.move_action import MoveAction  # noqa: PLC0415
        from ..models.push_action import PushAction  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        learner_id = d.pop("learner_id")

        task_id = d.pop("task_id")

        mode = EpisodeMode(d.pop("mode"))

        status = EpisodeStatus(d.pop("status"))

        network_version = d.pop("network_version")

        sigma = d.pop("sigma")

        search_seed = d.pop("search_seed")

        policy = []
        _policy = d.pop("policy")
        for policy_item_data in _policy:

            def _parse_policy_item(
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

            policy_item = _parse_policy_item(policy_item_data)

            policy.append(policy_item)

        greedy_policy = []
        _greedy_policy = d.pop("greedy_policy")
        for greedy_policy_item_data in _greedy_policy:

            def _parse_greedy_policy_item(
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

            greedy_policy_item = _parse_greedy_policy_item(greedy_policy_item_data)

            greedy_policy.append(greedy_policy_item)

        total_cost = d.pop("total_cost")

        nodes_expanded = d.pop("nodes_expanded")

        def _parse_reward(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        reward = _parse_reward(d.pop("reward"))

        created_at = d.pop("created_at")

        def _parse_rewarded_at(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        rewarded_at = _parse_rewarded_at(d.pop("rewarded_at"))

        def _parse_practice_job_id(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        practice_job_id = _parse_practice_job_id(d.pop("practice_job_id"))

        episode = cls(
            id=id,
            learner_id=learner_id,
            task_id=task_id,
            mode=mode,
            status=status,
            network_version=network_version,
            sigma=sigma,
            search_seed=search_seed,
            policy=policy,
            greedy_policy=greedy_policy,
            total_cost=total_cost,
            nodes_expanded=nodes_expanded,
            reward=reward,
            created_at=created_at,
            rewarded_at=rewarded_at,
            practice_job_id=practice_job_id,
        )

        episode.additional_properties = d
        return episode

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
