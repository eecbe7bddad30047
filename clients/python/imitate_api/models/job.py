from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.job_kind import JobKind
from ..models.job_status import JobStatus

if TYPE_CHECKING:
    from ..models.job_payload import JobPayload
    from ..models.job_progress import JobProgress
    from ..models.job_result import JobResult


T = TypeVar("T", bound="Job")


@_attrs_define
class Job:
    """A job of the queue.

    Attributes:
        id (int): Its id.
        learner_id (int): The learner it works for.
        kind (JobKind): What a job does.
        status (JobStatus): Where a job is in its life.
        payload (JobPayload): Its input.
        result (JobResult | None): Its output, once succeeded.
        error (None | str): The last error.
        progress (JobProgress | None): How far it got, while running.
        attempts (int): Attempts so far: the running one and those that failed. A takeover after a dead worker's lease
            ran out continues the attempt it interrupted and does not count.
        max_attempts (int): Failed attempts allowed: the job is marked failed at the last.
        takeovers (int): How often the job was taken over from a worker whose lease ran out (it crashed, was killed, or
            lost the database).
        max_takeovers (int): Takeovers in a row without progress allowed (10), more than attempts: after that many, the
            next lease that runs out fails the job, which may be what brings its workers down. A progress write ends the
            run.
        run_after (int): Not to be claimed before (ms since the epoch): the retry backoff.
        lease_owner (None | str): The worker holding the lease.
        lease_until (int | None): When the lease ends (ms since the epoch).
        created_at (int): Milliseconds since the Unix epoch.
        started_at (int | None): When it first started (ms since the epoch).
        finished_at (int | None): When it succeeded or failed (ms since the epoch).
    """

    id: int
    learner_id: int
    kind: JobKind
    status: JobStatus
    payload: JobPayload
    result: JobResult | None
    error: None | str
    progress: JobProgress | None
    attempts: int
    max_attempts: int
    takeovers: int
    max_takeovers: int
    run_after: int
    lease_owner: None | str
    lease_until: int | None
    created_at: int
    started_at: int | None
    finished_at: int | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.job_progress import JobProgress  # noqa: PLC0415
        from ..models.job_result import JobResult  # noqa: PLC0415

        id = self.id

        learner_id = self.learner_id

        kind = self.kind.value

        status = self.status.value

        payload = self.payload.to_dict()

        result: dict[str, Any] | None
        if isinstance(self.result, JobResult):
            result = self.result.to_dict()
        else:
            result = self.result

        error: None | str
        error = self.error

        progress: dict[str, Any] | None
        if isinstance(self.progress, JobProgress):
            progress = self.progress.to_dict()
        else:
            progress = self.progress

        attempts = self.attempts

        max_attempts = self.max_attempts

        takeovers = self.takeovers

        max_takeovers = self.max_takeovers

        run_after = self.run_after

        lease_owner: None | str
        lease_owner = self.lease_owner

        lease_until: int | None
        lease_until = self.lease_until

        created_at = self.created_at

        started_at: int | None
        started_at = self.started_at

        finished_at: int | None
        finished_at = self.finished_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "learner_id": learner_id,
                "kind": kind,
                "status": status,
                "payload": payload,
                "result": result,
                "error": error,
                "progress": progress,
                "attempts": attempts,
                "max_attempts": max_attempts,
                "takeovers": takeovers,
                "max_takeovers": max_takeovers,
                "run_after": run_after,
                "lease_owner": lease_owner,
                "lease_until": lease_until,
                "created_at": created_at,
                "started_at": started_at,
                "finished_at": finished_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_payload import JobPayload  # noqa: PLC0415
        from ..models.job_progress import JobProgress  # noqa: PLC0415
        from ..models.job_result import JobResult  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        learner_id = d.pop("learner_id")

        kind = JobKind(d.pop("kind"))

        status = JobStatus(d.pop("status"))

        payload = JobPayload.from_dict(d.pop("payload"))

        def _parse_result(data: object) -> JobResult | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                result_type_0 = JobResult.from_dict(data)

                return result_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobResult | None, data)

        result = _parse_result(d.pop("result"))

        def _parse_error(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        error = _parse_error(d.pop("error"))

        def _parse_progress(data: object) -> JobProgress | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                progress_type_0 = JobProgress.from_dict(data)

                return progress_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobProgress | None, data)

        progress = _parse_progress(d.pop("progress"))

        attempts = d.pop("attempts")

        max_attempts = d.pop("max_attempts")

        takeovers = d.pop("takeovers")

        max_takeovers = d.pop("max_takeovers")

        run_after = d.pop("run_after")

        def _parse_lease_owner(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        lease_owner = _parse_lease_owner(d.pop("lease_owner"))

        def _parse_lease_until(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        lease_until = _parse_lease_until(d.pop("lease_until"))

        created_at = d.pop("created_at")

        def _parse_started_at(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        started_at = _parse_started_at(d.pop("started_at"))

        def _parse_finished_at(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        finished_at = _parse_finished_at(d.pop("finished_at"))

        job = cls(
            id=id,
            learner_id=learner_id,
            kind=kind,
            status=status,
            payload=payload,
            result=result,
            error=error,
            progress=progress,
            attempts=attempts,
            max_attempts=max_attempts,
            takeovers=takeovers,
            max_takeovers=max_takeovers,
            run_after=run_after,
            lease_owner=lease_owner,
            lease_until=lease_until,
            created_at=created_at,
            started_at=started_at,
            finished_at=finished_at,
        )

        job.additional_properties = d
        return job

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
