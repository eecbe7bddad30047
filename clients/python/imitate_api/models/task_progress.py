from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TaskProgress")


@_attrs_define
class TaskProgress:
    """One task's progress.

    Attributes:
        task_id (int): The task.
        episodes (int): Episodes of it handed out.
        expected_reward (float | None): R̄ₖ: the latest reward of a greedy policy of it.
        expected_reward_version (int | None): The network version of that greedy policy.
        name (str): The task's name.
        best_reward (float | None): The best reward learned.
        best_possible (float | None): The most the task allows the learner to earn (its exhaustive search's); null for a
            task too large to search, and, after a restart, until the server plans an episode of the task again.
    """

    task_id: int
    episodes: int
    expected_reward: float | None
    expected_reward_version: int | None
    name: str
    best_reward: float | None
    best_possible: float | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        task_id = self.task_id

        episodes = self.episodes

        expected_reward: float | None
        expected_reward = self.expected_reward

        expected_reward_version: int | None
        expected_reward_version = self.expected_reward_version

        name = self.name

        best_reward: float | None
        best_reward = self.best_reward

        best_possible: float | None
        best_possible = self.best_possible

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "task_id": task_id,
                "episodes": episodes,
                "expected_reward": expected_reward,
                "expected_reward_version": expected_reward_version,
                "name": name,
                "best_reward": best_reward,
                "best_possible": best_possible,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        task_id = d.pop("task_id")

        episodes = d.pop("episodes")

        def _parse_expected_reward(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        expected_reward = _parse_expected_reward(d.pop("expected_reward"))

        def _parse_expected_reward_version(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        expected_reward_version = _parse_expected_reward_version(d.pop("expected_reward_version"))

        name = d.pop("name")

        def _parse_best_reward(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        best_reward = _parse_best_reward(d.pop("best_reward"))

        def _parse_best_possible(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        best_possible = _parse_best_possible(d.pop("best_possible"))

        task_progress = cls(
            task_id=task_id,
            episodes=episodes,
            expected_reward=expected_reward,
            expected_reward_version=expected_reward_version,
            name=name,
            best_reward=best_reward,
            best_possible=best_possible,
        )

        task_progress.additional_properties = d
        return task_progress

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
