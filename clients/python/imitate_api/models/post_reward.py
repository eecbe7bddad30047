from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="PostReward")


@_attrs_define
class PostReward:
    """A reward for an episode.

    Attributes:
        reward (float): The reward the environment gave the executed policy: finite, |reward| ≤ 1e12.
    """

    reward: float

    def to_dict(self) -> dict[str, Any]:
        reward = self.reward

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "reward": reward,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        reward = d.pop("reward")

        post_reward = cls(
            reward=reward,
        )

        return post_reward
