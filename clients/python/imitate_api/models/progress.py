from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.counters import Counters
    from ..models.job_counts import JobCounts
    from ..models.network_version import NetworkVersion
    from ..models.progress_event import ProgressEvent
    from ..models.reward_point import RewardPoint
    from ..models.task_progress import TaskProgress


T = TypeVar("T", bound="Progress")


@_attrs_define
class Progress:
    """Everything a dashboard shows of one learner.

    Attributes:
        learner_id (int): The learner.
        network_version (int): The current network version.
        sigma (float): σ of the next exploratory episode.
        explorations (int): Exploratory episodes so far.
        episodes (int): Episodes handed out.
        practical_experiences (int): p: episodes whose reward was posted.
        counters (Counters): Table 4.1's counters.
        targets (int): Distance targets accepted so far.
        reward_history (list[RewardPoint]): The latest rewarded episodes, oldest first (at most 2000).
        tasks (list[TaskProgress]):
        versions (list[NetworkVersion]):
        events (list[ProgressEvent]): The latest derivation and retraining events (at most 200).
        jobs (JobCounts): Jobs by status.
    """

    learner_id: int
    network_version: int
    sigma: float
    explorations: int
    episodes: int
    practical_experiences: int
    counters: Counters
    targets: int
    reward_history: list[RewardPoint]
    tasks: list[TaskProgress]
    versions: list[NetworkVersion]
    events: list[ProgressEvent]
    jobs: JobCounts
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        learner_id = self.learner_id

        network_version = self.network_version

        sigma = self.sigma

        explorations = self.explorations

        episodes = self.episodes

        practical_experiences = self.practical_experiences

        counters = self.counters.to_dict()

        targets = self.targets

        reward_history = []
        for reward_history_item_data in self.reward_history:
            reward_history_item = reward_history_item_data.to_dict()
            reward_history.append(reward_history_item)

        tasks = []
        for tasks_item_data in self.tasks:
            tasks_item = tasks_item_data.to_dict()
            tasks.append(tasks_item)

        versions = []
        for versions_item_data in self.versions:
            versions_item = versions_item_data.to_dict()
            versions.append(versions_item)

        events = []
        for events_item_data in self.events:
            events_item = events_item_data.to_dict()
            events.append(events_item)

        jobs = self.jobs.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "learner_id": learner_id,
                "network_version": network_version,
                "sigma": sigma,
                "explorations": explorations,
                "episodes": episodes,
                "practical_experiences": practical_experiences,
                "counters": counters,
                "targets": targets,
                "reward_history": reward_history,
                "tasks": tasks,
                "versions": versions,
                "events": events,
                "jobs": jobs,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.counters import Counters  # noqa: PLC0415
        from ..models.job_counts import JobCounts  # noqa: PLC0415
        from ..models.network_version import NetworkVersion  # noqa: PLC0415
        from ..models.progress_event import ProgressEvent  # noqa: PLC0415
        from ..models.reward_point import RewardPoint  # noqa: PLC0415
        from ..models.task_progress import TaskProgress  # noqa: PLC0415

        d = dict(src_dict)
        learner_id = d.pop("learner_id")

        network_version = d.pop("network_version")

        sigma = d.pop("sigma")

        explorations = d.pop("explorations")

        episodes = d.pop("episodes")

        practical_experiences = d.pop("practical_experiences")

        counters = Counters.from_dict(d.pop("counters"))

        targets = d.pop("targets")

        reward_history = []
        _reward_history = d.pop("reward_history")
        for reward_history_item_data in _reward_history:
            reward_history_item = RewardPoint.from_dict(reward_history_item_data)

            reward_history.append(reward_history_item)

        tasks = []
        _tasks = d.pop("tasks")
        for tasks_item_data in _tasks:
            tasks_item = TaskProgress.from_dict(tasks_item_data)

            tasks.append(tasks_item)

        versions = []
        _versions = d.pop("versions")
        for versions_item_data in _versions:
            versions_item = NetworkVersion.from_dict(versions_item_data)

            versions.append(versions_item)

        events = []
        _events = d.pop("events")
        for events_item_data in _events:
            events_item = ProgressEvent.from_dict(events_item_data)

            events.append(events_item)

        jobs = JobCounts.from_dict(d.pop("jobs"))

        progress = cls(
            learner_id=learner_id,
            network_version=network_version,
            sigma=sigma,
            explorations=explorations,
            episodes=episodes,
            practical_experiences=practical_experiences,
            counters=counters,
            targets=targets,
            reward_history=reward_history,
            tasks=tasks,
            versions=versions,
            events=events,
            jobs=jobs,
        )

        progress.additional_properties = d
        return progress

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
