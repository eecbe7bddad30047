"""`Imitate`: the imitate HTTP API as a researcher calls it, one method per operation.

A thin layer over the generated `imitate_api` (which stays importable for the HTTP details):
every method returns the answer's model or raises `ImitateError`, so no caller tests for an
`Error | Model | None`. Lists that the server pages are iterators that fetch page after page.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from types import ModuleType
from typing import Any, TypeVar

import httpx

from imitate_api import AuthenticatedClient, Client
from imitate_api.api.catalog import get_catalog_task, list_catalog
from imitate_api.api.domains import create_domain, get_domain, list_domains
from imitate_api.api.episodes import create_episode, get_episode, list_episodes, post_reward
from imitate_api.api.jobs import get_job, list_jobs, start_practice
from imitate_api.api.learners import create_learner, get_learner, get_progress, list_learners
from imitate_api.api.networks import export_network, get_network, list_networks
from imitate_api.api.system import healthz
from imitate_api.api.tasks import create_task, get_task, list_tasks
from imitate_api.models import (
    AgentSpec,
    CatalogEntry,
    CreateEpisode,
    CreateEpisodeMode,
    CreateLearner,
    CreateTaskFromCatalog,
    CreateTaskFromSpec,
    Domain,
    DomainFile,
    Episode,
    Error,
    Health,
    Job,
    JobStatus,
    Learner,
    LearningConfigInput,
    NetworkDocument,
    NetworkVersion,
    PostReward,
    Progress,
    RewardOutcome,
    StartPractice,
    Task,
    TaskSpec,
    TaskView,
)
from imitate_api.types import UNSET

from ._errors import ImitateError

DEFAULT_URL = "http://127.0.0.1:8080"
# Planning an exploratory episode of a large task takes seconds; a request that takes longer
# than this is a server in trouble, not one still thinking.
DEFAULT_TIMEOUT = 30.0
PAGE_SIZE = 100  # the server's default page, at most 1000

T = TypeVar("T")


def _id(value: Any) -> int:
    """An id, from an id or from a model that has one (a Learner, a TaskView, a Job, …)."""
    return value if isinstance(value, int) else int(value.id)


def _domain(value: Any) -> Any:
    """What a request says of its domain: UNSET (the household), an id, or a domain file."""
    if value is None:
        return UNSET
    if isinstance(value, (int, Domain)):
        return _id(value)
    return value if isinstance(value, DomainFile) else DomainFile.from_dict(value)


class Imitate:
    """A client of `imitate serve`.

        imitate = Imitate()                      # IMITATE_URL and IMITATE_TOKEN, or the defaults
        imitate = Imitate("http://host:8080", token="…", timeout=60)

    ``url`` defaults to $IMITATE_URL, then http://127.0.0.1:8080; ``token`` (the server's write
    token) to $IMITATE_TOKEN; no token (None, or an empty string, which also overrides the
    environment) sends no ``Authorization`` header at all, which is what a server started
    without ``--token-file`` expects. ``timeout`` is in seconds, per request.

    Every method raises `ImitateError` (with the server's ``code``, ``message`` and HTTP
    ``status``) when the server refuses or fails, or cannot be reached. Use it as a context
    manager, or call `close()`, to close its connections.
    """

    def __init__(
        self,
        url: str | None = None,
        token: str | None = None,
        *,
        timeout: float = DEFAULT_TIMEOUT,
        httpx_args: dict[str, Any] | None = None,
    ):
        self.url = (url or os.environ.get("IMITATE_URL") or DEFAULT_URL).rstrip("/")
        if token is None:
            token = os.environ.get("IMITATE_TOKEN")
        # An empty bearer is an illegal header value for httpx, and means "no token" anyway.
        self.token = token.strip() if token and token.strip() else None
        options: dict[str, Any] = {"base_url": self.url, "timeout": httpx.Timeout(timeout)}
        if httpx_args:
            options["httpx_args"] = httpx_args
        self.raw: Client | AuthenticatedClient = (
            AuthenticatedClient(token=self.token, **options) if self.token else Client(**options)
        )

    def __repr__(self) -> str:
        return f"Imitate(url={self.url!r}, token={'***' if self.token else None})"

    def __enter__(self) -> Imitate:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        self.raw.get_httpx_client().close()

    # --- the one place answers are turned into models or errors

    def _call(self, operation: ModuleType, what: str, **kwargs: Any) -> Any:
        method, _, path = what.partition(" ")
        try:
            response = operation.sync_detailed(client=self.raw, **kwargs)
        except httpx.TimeoutException as e:
            raise ImitateError("timeout", f"no answer from {self.url}: {e}", method=method, path=path) from e
        except httpx.HTTPError as e:
            raise ImitateError("connection", f"cannot reach {self.url}: {e}", method=method, path=path) from e
        status = int(response.status_code)
        parsed = response.parsed
        if 200 <= status < 300 and parsed is not None and not isinstance(parsed, Error):
            return parsed
        raise ImitateError.from_answer(status, response.content, method=method, path=path)

    def _pages(self, fetch: Callable[[int, int], list[T]], page_size: int) -> Iterator[T]:
        if not 1 <= page_size <= 1000:
            raise ValueError(f"page_size must be from 1 to 1000, not {page_size}")
        after = 0
        while True:
            page = fetch(after, page_size)
            yield from page
            if len(page) < page_size:
                return
            after = _id(page[-1])  # pages are by id: the next starts after the last one seen

    # --- the service

    def health(self) -> Health:
        """`GET /healthz`: the server is up (status, uptime)."""
        return self._call(healthz, "GET /healthz")

    # --- the catalog

    def catalog(self) -> list[CatalogEntry]:
        """The built-in task catalog."""
        return self._call(list_catalog, "GET /v1/catalog")

    def get_catalog_task(self, catalog_id: str) -> Task:
        """One catalog task in full (demonstration, environment, reward)."""
        return self._call(get_catalog_task, "GET /v1/catalog/{id}", id=catalog_id)

    # --- domains

    def create_domain(self, file: DomainFile | dict[str, Any]) -> Domain:
        """Stores a domain file (`domains/*.json`, as `imitate domain check` reads it), or finds
        the same file stored before; its ``id`` names it in tasks and learners. A fault in the
        file is an `ImitateError` (422) that names it."""
        body = file if isinstance(file, DomainFile) else DomainFile.from_dict(file)
        return self._call(create_domain, "POST /v1/domains", body=body)

    def get_domain(self, domain: int | Domain) -> Domain:
        """One domain; 0 is the built-in household."""
        return self._call(get_domain, "GET /v1/domains/{id}", id=_id(domain))

    def domains(self, *, page_size: int = PAGE_SIZE) -> Iterator[Domain]:
        """Every stored domain, in id order (the built-in household, 0, is not listed)."""
        return self._pages(
            lambda after, limit: self._call(list_domains, "GET /v1/domains", after=after, limit=limit), page_size
        )

    # --- learners

    def create_learner(
        self,
        name: str | None = None,
        *,
        seed: int | None = None,
        agent: AgentSpec | dict[str, Any] | None = None,
        config: LearningConfigInput | dict[str, Any] | None = None,
        domain: int | Domain | None = None,
    ) -> Learner:
        """A new learner (the report's imitator and constants unless ``agent`` and ``config``);
        of ``domain`` (an id or a stored `Domain`; the household if None), whose imitator it is
        unless ``agent`` says otherwise."""
        body = CreateLearner(
            domain=_domain(domain),
            name=UNSET if name is None else name,
            seed=UNSET if seed is None else seed,
            agent=UNSET if agent is None else agent if isinstance(agent, AgentSpec) else AgentSpec.from_dict(agent),
            config=UNSET
            if config is None
            else config
            if isinstance(config, LearningConfigInput)
            else LearningConfigInput.from_dict(config),
        )
        return self._call(create_learner, "POST /v1/learners", body=body)

    def get_learner(self, learner: int | Learner) -> Learner:
        return self._call(get_learner, "GET /v1/learners/{id}", id=_id(learner))

    def learners(self, *, page_size: int = PAGE_SIZE) -> Iterator[Learner]:
        """Every learner, in id order, fetched a page at a time."""
        return self._pages(
            lambda after, limit: self._call(list_learners, "GET /v1/learners", after=after, limit=limit), page_size
        )

    def progress(self, learner: int | Learner) -> Progress:
        """What a dashboard shows: network version, counters, jobs, rewards, per-task progress."""
        return self._call(get_progress, "GET /v1/learners/{id}/progress", id=_id(learner))

    # --- tasks

    def create_task(
        self,
        catalog_id: str | None = None,
        *,
        spec: TaskSpec | dict[str, Any] | None = None,
        domain: int | Domain | DomainFile | dict[str, Any] | None = None,
    ) -> TaskView:
        """Stores a task: a catalog instance by id, or a task of your own (``spec``) of
        ``domain`` (a stored domain or its id, or a domain file, stored if new; the household
        if None)."""
        if (catalog_id is None) == (spec is None):
            raise ValueError("give either a catalog_id or a spec")
        if spec is None:
            if domain is not None:
                raise ValueError("catalog tasks are the household's: give no domain")
            body: CreateTaskFromCatalog | CreateTaskFromSpec = CreateTaskFromCatalog(catalog_id=catalog_id)
        else:
            body = CreateTaskFromSpec(
                task=spec if isinstance(spec, TaskSpec) else TaskSpec.from_dict(spec), domain=_domain(domain)
            )
        return self._call(create_task, "POST /v1/tasks", body=body)

    def get_task(self, task: int | TaskView) -> TaskView:
        return self._call(get_task, "GET /v1/tasks/{id}", id=_id(task))

    def tasks(self, *, page_size: int = PAGE_SIZE) -> Iterator[TaskView]:
        """Every stored task, in id order, fetched a page at a time."""
        return self._pages(
            lambda after, limit: self._call(list_tasks, "GET /v1/tasks", after=after, limit=limit), page_size
        )

    # --- episodes

    def plan_episode(
        self, learner: int | Learner, task: int | TaskView, mode: str | CreateEpisodeMode = "auto"
    ) -> Episode:
        """The server plans an episode of ``task`` for ``learner``: execute its ``policy`` and
        post the reward it earned. ``mode``: "auto" (explore, but exploit once after a new
        network version), "explore" or "exploit"."""
        body = CreateEpisode(task_id=_id(task), mode=CreateEpisodeMode(mode))
        return self._call(create_episode, "POST /v1/learners/{id}/episodes", id=_id(learner), body=body)

    def post_reward(self, episode: int | Episode, reward: float) -> RewardOutcome:
        """The reward the episode's policy earned; a better one than expected queues a
        derivation job (``outcome.job``). Posting the same reward again is a duplicate, not an
        error."""
        return self._call(
            post_reward, "POST /v1/episodes/{id}/reward", id=_id(episode), body=PostReward(reward=float(reward))
        )

    def get_episode(self, episode: int | Episode) -> Episode:
        return self._call(get_episode, "GET /v1/episodes/{id}", id=_id(episode))

    def episodes(self, learner: int | Learner, *, page_size: int = PAGE_SIZE) -> Iterator[Episode]:
        """A learner's episodes, in id order, fetched a page at a time."""
        learner_id = _id(learner)
        return self._pages(
            lambda after, limit: self._call(
                list_episodes, "GET /v1/learners/{id}/episodes", id=learner_id, after=after, limit=limit
            ),
            page_size,
        )

    # --- jobs

    def start_practice(
        self,
        learner: int | Learner,
        episodes: int,
        *,
        task_ids: list[int] | None = None,
        catalog_ids: list[str] | None = None,
        seed: int | None = None,
    ) -> Job:
        """A practice job: the server runs ``episodes`` episodes of these tasks against its own
        simulator (and the learning they set off). `wait` for it."""
        body = StartPractice(
            episodes=episodes,
            task_ids=UNSET if task_ids is None else list(task_ids),
            catalog_ids=UNSET if catalog_ids is None else list(catalog_ids),
            seed=UNSET if seed is None else seed,
        )
        return self._call(start_practice, "POST /v1/learners/{id}/practice", id=_id(learner), body=body)

    def get_job(self, job: int | Job) -> Job:
        return self._call(get_job, "GET /v1/jobs/{id}", id=_id(job))

    def jobs(
        self,
        learner: int | Learner | None = None,
        *,
        status: str | JobStatus | None = None,
        page_size: int = PAGE_SIZE,
    ) -> Iterator[Job]:
        """Jobs (of one learner, in one status), in id order, fetched a page at a time."""
        learner_id = UNSET if learner is None else _id(learner)
        wanted = UNSET if status is None else JobStatus(status)
        return self._pages(
            lambda after, limit: self._call(
                list_jobs, "GET /v1/jobs", learner_id=learner_id, status=wanted, after=after, limit=limit
            ),
            page_size,
        )

    def wait(self, job: int | Job, *, timeout: float = 600.0, check: bool = True) -> Job:
        """Polls a job until it has succeeded or failed, and returns it as it ended.

        Raises `ImitateError` with code `job_failed` (the job in ``error.job``) when it failed
        and ``check`` is true, and with code `timeout` when it is still queued or running after
        ``timeout`` seconds. A derivation's retraining is a job of its own: `wait_idle` waits
        for everything a learner has queued."""
        deadline = time.monotonic() + timeout
        delay = 0.05
        while True:
            current = self.get_job(job)
            if current.status in (JobStatus.SUCCEEDED, JobStatus.FAILED):
                if check and current.status == JobStatus.FAILED:
                    error = ImitateError(
                        "job_failed",
                        f"{current.kind} job {current.id} failed: {current.error}",
                        method="GET",
                        path=f"/v1/jobs/{current.id}",
                    )
                    error.job = current
                    raise error
                return current
            if time.monotonic() + delay > deadline:
                raise ImitateError(
                    "timeout",
                    f"{current.kind} job {current.id} still {current.status} after {timeout:g} s",
                    method="GET",
                    path=f"/v1/jobs/{current.id}",
                )
            time.sleep(delay)
            delay = min(delay * 2, 1.0)  # quick for a short job, gentle for a long practice

    def wait_idle(self, learner: int | Learner, *, timeout: float = 600.0) -> Progress:
        """Polls a learner's progress until none of its jobs is queued or running (twice in a
        row: a succeeding derivation queues its retraining), and returns that progress."""
        deadline = time.monotonic() + timeout
        idle = 0
        while True:
            current = self.progress(learner)
            idle = idle + 1 if current.jobs.queued == 0 and current.jobs.running == 0 else 0
            if idle >= 2:
                return current
            if time.monotonic() > deadline:
                raise ImitateError(
                    "timeout",
                    f"learner {_id(learner)} still has jobs after {timeout:g} s: {current.jobs.queued} queued, "
                    f"{current.jobs.running} running",
                    method="GET",
                    path=f"/v1/learners/{_id(learner)}/progress",
                )
            time.sleep(0.1)

    # --- networks

    def networks(self, learner: int | Learner) -> list[NetworkVersion]:
        """A learner's network versions (metadata, not the weights)."""
        return self._call(list_networks, "GET /v1/learners/{id}/networks", id=_id(learner))

    def get_network(self, learner: int | Learner, version: int) -> NetworkVersion:
        return self._call(get_network, "GET /v1/learners/{id}/networks/{version}", id=_id(learner), version=version)

    def export_network(self, learner: int | Learner, version: int) -> NetworkDocument:
        """A network version as the file `imitate plan --network` loads (``.to_dict()``, then JSON)."""
        return self._call(
            export_network, "GET /v1/learners/{id}/networks/{version}/export", id=_id(learner), version=version
        )
