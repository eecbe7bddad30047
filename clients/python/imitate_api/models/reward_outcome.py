from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.episode import Episode
    from ..models.job import Job


T = TypeVar("T", bound="RewardOutcome")


@_attrs_define
class RewardOutcome:
    """What posting a reward did.

    Attributes:
        episode (Episode): An episode: a policy handed out, and its reward once posted.
        duplicate (bool): Whether this post repeated one already accepted.
        expected_reward (float | None): The expected reward R̄ₖ it was compared with.
        job (Job | None):
    """

    episode: Episode
    duplicate: bool
    expected_reward: float | None
    job: Job | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.job import Job  # noqa: PLC0415

        episode = self.episode.to_dict()

        duplicate = self.duplicate

        expected_reward: float | None
        expected_reward = self.expected_reward

        job: dict[str, Any] | None
        if isinstance(self.job, Job):
            job = self.job.to_dict()
        else:
            job = self.job

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "episode": episode,
                "duplicate": duplicate,
                "expected_reward": expected_reward,
                "job": job,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.episode import Episode  # noqa: PLC0415
        from ..models.job import Job  # noqa: PLC0415

        d = dict(src_dict)
        episode = Episode.from_dict(d.pop("episode"))

        duplicate = d.pop("duplicate")

        def _parse_expected_reward(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        expected_reward = _parse_expected_reward(d.pop("expected_reward"))

        def _parse_job(data: object) -> Job | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                job_type_0 = Job.from_dict(data)

                return job_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Job | None, data)

        job = _parse_job(d.pop("job"))

        reward_outcome = cls(
            episode=episode,
            duplicate=duplicate,
            expected_reward=expected_reward,
            job=job,
        )

        reward_outcome.additional_properties = d
        return reward_outcome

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
