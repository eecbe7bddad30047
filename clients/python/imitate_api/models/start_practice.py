from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="StartPractice")


@_attrs_define
class StartPractice:
    """A request to start a practice job against the built-in simulator.

    Attributes:
        episodes (int): How many episodes to run (at most this server's limit, 10000).
        task_ids (list[int] | Unset): Stored tasks to practise; an unknown one is refused with 422.
        catalog_ids (list[str] | Unset): Catalog instances to practise; a stored task is made for each one not yet
            stored. With neither list, the `simple` set. At most 1000 tasks in all.
        seed (int | None | Unset): The seed of the task choice; 1 if absent.
    """

    episodes: int
    task_ids: list[int] | Unset = UNSET
    catalog_ids: list[str] | Unset = UNSET
    seed: int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        episodes = self.episodes

        task_ids: list[int] | Unset = UNSET
        if not isinstance(self.task_ids, Unset):
            task_ids = self.task_ids

        catalog_ids: list[str] | Unset = UNSET
        if not isinstance(self.catalog_ids, Unset):
            catalog_ids = self.catalog_ids

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "episodes": episodes,
            }
        )
        if task_ids is not UNSET:
            field_dict["task_ids"] = task_ids
        if catalog_ids is not UNSET:
            field_dict["catalog_ids"] = catalog_ids
        if seed is not UNSET:
            field_dict["seed"] = seed

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        episodes = d.pop("episodes")

        task_ids = cast(list[int], d.pop("task_ids", UNSET))

        catalog_ids = cast(list[str], d.pop("catalog_ids", UNSET))

        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))

        start_practice = cls(
            episodes=episodes,
            task_ids=task_ids,
            catalog_ids=catalog_ids,
            seed=seed,
        )

        return start_practice
