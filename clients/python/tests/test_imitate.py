"""The hand-written layer, imitate_client.Imitate, against the live servers of conftest.py: with a
write token and without one."""

from __future__ import annotations

import json
import pathlib
import re
import socket
import threading
import time

import httpx
import pytest

import imitate_client
from imitate_client import (
    Domain,
    Episode,
    EpisodeMode,
    Imitate,
    ImitateError,
    Job,
    JobStatus,
    Learner,
    Progress,
    RewardOutcome,
    TaskView,
)


class Requests:
    """Records the requests an Imitate sends (an httpx event hook)."""

    def __init__(self):
        self.seen: list[httpx.Request] = []

    def __call__(self, request: httpx.Request) -> None:
        self.seen.append(request)

    def args(self) -> dict:
        return {"event_hooks": {"request": [self]}}


def test_url_and_token_come_from_the_environment(server, monkeypatch):
    url, token = server
    monkeypatch.setenv("IMITATE_URL", url + "/")
    monkeypatch.setenv("IMITATE_TOKEN", token)
    requests = Requests()
    with Imitate(httpx_args=requests.args()) as imitate:
        assert imitate.url == url
        learner = imitate.create_learner("from-the-environment")
    assert isinstance(learner, Learner) and learner.name == "from-the-environment"
    assert requests.seen[-1].headers["authorization"] == f"Bearer {token}"
    assert token not in repr(imitate)


def test_arguments_win_over_the_environment(server, monkeypatch):
    url, token = server
    monkeypatch.setenv("IMITATE_URL", "http://127.0.0.1:9")  # the discard port: nothing answers
    monkeypatch.setenv("IMITATE_TOKEN", "not-the-token")
    with Imitate(url, token) as imitate:
        assert imitate.create_learner("arguments").name == "arguments"


@pytest.mark.parametrize("token", [None, "", "  "], ids=["no token", "empty", "blank"])
def test_without_a_token_no_authorization_header_is_sent(tokenless_server, monkeypatch, token):
    url, _ = tokenless_server
    if token is not None:
        monkeypatch.setenv("IMITATE_TOKEN", token)
    requests = Requests()
    with Imitate(url, httpx_args=requests.args()) as imitate:
        learner = imitate.create_learner("tokenless")
        task = imitate.create_task("simple-00")
        episode = imitate.plan_episode(learner, task, "exploit")
        outcome = imitate.post_reward(episode, 0.0)
    assert imitate.token is None
    assert isinstance(outcome, RewardOutcome) and not outcome.duplicate
    assert [r.method for r in requests.seen] == ["POST"] * 4
    assert all("authorization" not in r.headers for r in requests.seen)


def test_an_empty_token_argument_overrides_the_environment(tokenless_server, monkeypatch):
    url, _ = tokenless_server
    monkeypatch.setenv("IMITATE_TOKEN", "from-the-environment")
    with Imitate(url, "") as imitate:
        assert imitate.token is None
        assert imitate.create_learner("explicitly-tokenless").id >= 1


def test_a_refusal_is_one_exception_with_code_message_and_status(server):
    url, token = server
    with Imitate(url, token) as imitate:
        with pytest.raises(ImitateError) as missing:
            imitate.get_learner(987654)
        with pytest.raises(ImitateError) as invalid:
            imitate.plan_episode(imitate.create_learner("no-task"), 987654)
        with pytest.raises(ImitateError) as unknown:
            imitate.create_task("no-such-catalog-task")
    assert (missing.value.status, missing.value.code) == (404, "not_found")
    assert "987654" in missing.value.message
    assert (missing.value.method, missing.value.path) == ("GET", "/v1/learners/{id}")
    assert "404 not_found" in str(missing.value)
    assert (invalid.value.status, invalid.value.code) == (422, "invalid")
    assert unknown.value.status == 404 and "no-such-catalog-task" in unknown.value.message


def test_a_write_without_the_token_is_refused_but_reads_need_none(server):
    url, token = server
    with Imitate(url, None) as anonymous:
        with pytest.raises(ImitateError) as refused:
            anonymous.create_learner("nobody")
        assert anonymous.health().status == "ok"
        assert len(anonymous.catalog()) > 0
    assert (refused.value.status, refused.value.code) == (401, "unauthorized")
    with Imitate(url, "wrong") as wrong, pytest.raises(ImitateError) as refused_wrong:
        wrong.create_learner("nobody")
    assert refused_wrong.value.status == 401


def test_an_unreachable_server_is_the_same_exception_without_a_status():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed again below: nothing listens there
    with Imitate(f"http://127.0.0.1:{port}") as imitate, pytest.raises(ImitateError) as unreachable:
        imitate.health()
    assert (unreachable.value.status, unreachable.value.code) == (None, "connection")


def test_requests_time_out_by_default():
    assert Imitate("http://127.0.0.1:9").raw.get_httpx_client().timeout.read == 30.0
    # A server that accepts the connection and never answers.
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    accepted: list[socket.socket] = []
    thread = threading.Thread(target=lambda: accepted.append(listener.accept()[0]), daemon=True)
    thread.start()
    try:
        started = time.monotonic()
        with Imitate(f"http://127.0.0.1:{listener.getsockname()[1]}", timeout=0.5) as imitate:
            with pytest.raises(ImitateError) as silent:
                imitate.health()
        assert silent.value.code == "timeout" and silent.value.status is None
        assert time.monotonic() - started < 5
    finally:
        for s in accepted:
            s.close()
        listener.close()


def test_paged_lists_are_iterated_page_after_page(server):
    url, token = server
    requests = Requests()
    with Imitate(url, token, httpx_args=requests.args()) as imitate:
        made = [imitate.create_learner(f"paged-{i}").id for i in range(5)]
        requests.seen.clear()
        listed = [learner.id for learner in imitate.learners(page_size=2)]
        pages = [r for r in requests.seen if r.url.path == "/v1/learners"]
        assert listed == sorted(set(listed)), "in id order, each once"
        assert set(made) <= set(listed)
        # Every page but the last is full; the last is short (or empty when the count is even).
        assert len(pages) == len(listed) // 2 + 1
        assert [r.url.params["after"] for r in pages[:2]] == ["0", str(listed[1])]

        learner = imitate.create_learner("episodes", seed=2)
        task = imitate.create_task("simple-00")
        for _ in range(3):
            imitate.post_reward(imitate.plan_episode(learner, task, "explore"), 0.0)
        episodes = list(imitate.episodes(learner, page_size=2))
        assert all(isinstance(e, Episode) for e in episodes)
        assert len(episodes) == 3 and [e.id for e in episodes] == sorted(e.id for e in episodes)
        assert {t.id for t in imitate.tasks(page_size=1)} >= {task.id}
        with pytest.raises(ValueError):
            list(imitate.learners(page_size=0))


def test_wait_polls_a_job_until_it_is_done(server):
    url, token = server
    with Imitate(url, token) as imitate:
        learner = imitate.create_learner("practice", seed=4)
        job = imitate.start_practice(learner, 4, catalog_ids=["simple-00"], seed=1)
        assert isinstance(job, Job) and job.status in (JobStatus.QUEUED, JobStatus.RUNNING, JobStatus.SUCCEEDED)
        done = imitate.wait(job, timeout=240)
        assert done.id == job.id and done.status == JobStatus.SUCCEEDED
        progress = imitate.wait_idle(learner, timeout=240)
        assert isinstance(progress, Progress) and progress.practical_experiences == 4
        assert [j.id for j in imitate.jobs(learner, status="succeeded")][0] == job.id
        assert all(e.mode in (EpisodeMode.EXPLORE, EpisodeMode.EXPLOIT) for e in imitate.episodes(learner))


def test_wait_gives_up_after_its_timeout(server):
    url, token = server
    with Imitate(url, token) as imitate:
        learner = imitate.create_learner("long-practice", seed=5)
        # Still queued or running at the first look: a practice of 30 episodes takes seconds.
        job = imitate.start_practice(learner, 30, catalog_ids=["simple-00"], seed=1)
        with pytest.raises(ImitateError) as late:
            imitate.wait(job, timeout=0)
        assert late.value.code == "timeout" and f"job {job.id}" in late.value.message


def test_a_task_of_ones_own_is_created_from_a_dict(server):
    url, token = server
    world = {
        "objects": [
            {"name": "Can", "features": {"color": "GREEN"}, "mobility": "carriable"},
            {"name": "Bin", "features": {"color": "BLACK"}, "mobility": "disposal"},
        ]
    }
    spec = {
        "id": "cans-from-a-dict",
        "demonstration": {
            "scripted": {"environment": world, "actions": [{"move": "Can"}, {"grab": "Can"}, {"move": "Bin"}, "drop"]}
        },
        "environment": world,
        "reward": {"score": {"rule": "trash-cleaning", "trash": ["Can"], "bin": "Bin", "per_piece": 80.0}},
    }
    with Imitate(url, token) as imitate:
        created = imitate.create_task(spec=spec)
        assert isinstance(created, TaskView) and (created.name, created.n_objects) == ("cans-from-a-dict", 2)
        assert imitate.get_task(created).id == created.id
        with pytest.raises(ValueError):
            imitate.create_task()
        with pytest.raises(ValueError):
            imitate.create_task("simple-00", spec=spec)


def test_a_domain_of_ones_own_serves_its_tasks_and_learners(server):
    url, token = server
    root = pathlib.Path(__file__).resolve().parents[3]
    kitchen = json.loads((root / "domains" / "kitchen.json").read_text())
    cup = json.loads((root / "domains" / "kitchen-tasks" / "cup-in-cupboard.json").read_text())
    with Imitate(url, token) as imitate:
        domain = imitate.create_domain(kitchen)
        assert isinstance(domain, Domain) and domain.name == "kitchen" and domain.id > 0
        assert domain.observed_links == ["in", "on"]
        # The file as served (a DomainFile) stores as the same domain; the household is 0.
        assert imitate.create_domain(imitate.get_domain(domain).file).id == domain.id
        assert imitate.get_domain(0).name == "household"
        assert domain.id in [d.id for d in imitate.domains()]
        task = imitate.create_task(spec=cup, domain=domain)
        assert (task.domain_id, task.domain_name) == (domain.id, "kitchen")
        inline = imitate.create_task(spec=cup, domain=kitchen)
        assert inline.domain_id == domain.id
        learner = imitate.create_learner("kitchen", domain=domain.id)
        assert learner.domain_id == domain.id
        assert sorted(learner.agent.actions.to_dict()) == ["move", "pick", "place-in", "place-on"]
        episode = imitate.plan_episode(learner, task, "explore")
        assert episode.task_id == task.id
        broken = dict(kitchen, imitator=["slide-into", "fly"])
        with pytest.raises(ImitateError) as refused:
            imitate.create_domain(broken)
        assert refused.value.status == 422 and "fly" in refused.value.message
        with pytest.raises(ImitateError) as refused:
            imitate.plan_episode(imitate.create_learner("household"), task)
        assert refused.value.status == 422 and "learns in domain 0 (household)" in refused.value.message


def test_public_names_say_what_they_are():
    for name in imitate_client.__all__:
        value = getattr(imitate_client, name)
        assert not re.search(r"Type\d|(Rule){2}|(Error){2}|(Asset){2}|Item$", name), name
        if isinstance(value, type):
            # No alias over a generated name: reprs and tracebacks show the same name.
            assert value.__name__ == name, f"{name} is {value.__name__}"
