from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.create_episode_mode import CreateEpisodeMode
from ..types import UNSET, Unset

T = TypeVar("T", bound="CreateEpisode")


@_attrs_define
class CreateEpisode:
    """A request to plan an episode.

    Attributes:
        task_id (int): The stored task; an unknown one is refused with 422.
        mode (CreateEpisodeMode | Unset): How to plan: `auto` exploits while the greedy policy's reward is unknown and
            explores after. Default: CreateEpisodeMode.AUTO.
    """

    task_id: int
    mode: CreateEpisodeMode | Unset = CreateEpisodeMode.AUTO

    def to_dict(self) -> dict[str, Any]:
        task_id = self.task_id

        mode: str | Unset = UNSET
        if not isinstance(self.mode, Unset):
            mode = self.mode.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "task_id": task_id,
            }
        )
        if mode is not UNSET:
            field_dict["mode"] = mode

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        task_id = d.pop("task_id")

        _mode = d.pop("mode", UNSET)
        mode: CreateEpisodeMode | Unset
        if isinstance(_mode, Unset):
            mode = UNSET
        else:
            mode = CreateEpisodeMode(_mode)

        create_episode = cls(
            task_id=task_id,
            mode=mode,
        )

        return create_episode
