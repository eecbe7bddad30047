from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.episode_mode import EpisodeMode

T = TypeVar("T", bound="RewardPoint")


@_attrs_define
class RewardPoint:
    """One rewarded episode of a learner's reward history.

    Attributes:
        episode_id (int): The episode.
        task_id (int): Its task.
        mode (EpisodeMode): How an episode was planned: greedy or on sampled distances.
        network_version (int): The network version planned with.
        sigma (float): σ of exploration (0 for exploit).
        reward (float): Its reward.
        at (int): When the reward was posted (ms since the epoch).
    """

    episode_id: int
    task_id: int
    mode: EpisodeMode
    network_version: int
    sigma: float
    reward: float
    at: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        episode_id = self.episode_id

        task_id = self.task_id

        mode = self.mode.value

        network_version = self.network_version

        sigma = self.sigma

        reward = self.reward

        at = self.at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "episode_id": episode_id,
                "task_id": task_id,
                "mode": mode,
                "network_version": network_version,
                "sigma": sigma,
                "reward": reward,
                "at": at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        episode_id = d.pop("episode_id")

        task_id = d.pop("task_id")

        mode = EpisodeMode(d.pop("mode"))

        network_version = d.pop("network_version")

        sigma = d.pop("sigma")

        reward = d.pop("reward")

        at = d.pop("at")

        reward_point = cls(
            episode_id=episode_id,
            task_id=task_id,
            mode=mode,
            network_version=network_version,
            sigma=sigma,
            reward=reward,
            at=at,
        )

        reward_point.additional_properties = d
        return reward_point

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
