"""The generated layer, imitate_api, and the example, against the live servers of conftest.py.

pytest clients/python/tests          # with imitate-client installed (scripts/python-client-test)
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time

import pytest
from conftest import REPO

from imitate_client import Mobility

from imitate_api import AuthenticatedClient, Client
from imitate_api.api.episodes import create_episode, post_reward
from imitate_api.api.learners import create_learner, get_learner, get_progress
from imitate_api.api.tasks import create_task
from imitate_api.models import (
    Counters,
    CreateEpisode,
    CreateEpisodeMode,
    CreateLearner,
    CreateTaskFromCatalog,
    CreateTaskFromSpec,
    DropAction,
    Environment,
    Episode,
    EpisodeMode,
    Error,
    Features,
    GrabAction,
    JobCounts,
    Learner,
    MoveAction,
    ObjectSpec,
    PostReward,
    Progress,
    PushAction,
    RewardOutcome,
    RewardPoint,
    RewardSpec,
    ScriptedDemonstration,
    ScriptedDemonstrationSpec,
    TaskProgress,
    TaskSpec,
    TaskView,
    TrashCleaningRule,
    TrashCleaningRuleKind,
)

EXAMPLE = REPO / "clients/python/examples/train.py"
EXAMPLE_TIMEOUT = 300.0


@pytest.fixture
def client(server):
    url, token = server
    with AuthenticatedClient(base_url=url, token=token, timeout=30.0) as c:
        yield c


def run_example(server, *args: str, token: str | None = None) -> subprocess.CompletedProcess:
    """Runs examples/train.py with IMITATE_URL of `server` and IMITATE_TOKEN `token` (default:
    the server's own; unset when that is None too, as for a server without a token)."""
    url, right_token = server
    env = dict(os.environ, IMITATE_URL=url)
    env.pop("IMITATE_TOKEN", None)
    token = right_token if token is None else token
    if token is not None:
        env["IMITATE_TOKEN"] = token
    return subprocess.run(
        [sys.executable, str(EXAMPLE), *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=EXAMPLE_TIMEOUT,
    )


def test_the_example_trains_a_learner_that_improves(server):
    started = time.monotonic()
    result = run_example(server)
    print(f"\n--- examples/train.py ({time.monotonic() - started:.1f} s, exit {result.returncode}):")
    print(result.stdout + result.stderr)
    assert result.returncode == 0, result.stderr
    assert "the learner improved" in result.stdout
    version = re.search(r"the learner improved: network version (\d+)", result.stdout)
    assert version and int(version.group(1)) >= 1


@pytest.mark.parametrize("token", [None, ""], ids=["IMITATE_TOKEN unset", "IMITATE_TOKEN empty"])
def test_the_example_trains_against_a_server_without_a_token(tokenless_server, token):
    # It used to send `Authorization: Bearer ` and fail: "Illegal header value b'Bearer '".
    result = run_example(tokenless_server, "--until-version", "1", token=token)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "network version" in result.stdout


def test_the_example_takes_url_and_token_from_the_command_line(server):
    url, token = server
    result = run_example(server, "--url", url, "--token", token, "--until-version", "1", token="wrong")
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_example_says_when_the_token_is_wrong(server):
    result = run_example(server, token="wrong")
    assert result.returncode == 2
    assert "401 unauthorized" in result.stderr


def test_an_unknown_learner_is_a_typed_404(client):
    response = get_learner.sync_detailed(id=987654, client=client)
    assert response.status_code == 404
    assert isinstance(response.parsed, Error)
    assert response.parsed.error.code == "not_found"
    assert "987654" in response.parsed.error.message


def test_a_write_without_the_token_is_a_typed_401(server):
    url, _ = server
    with AuthenticatedClient(base_url=url, token="not-the-token") as wrong:
        response = create_learner.sync_detailed(client=wrong, body=CreateLearner(name="nobody"))
    assert response.status_code == 401
    assert isinstance(response.parsed, Error)
    assert response.parsed.error.code == "unauthorized"
    # Reads need no token.
    with Client(base_url=url) as anonymous:
        assert get_learner.sync_detailed(id=987654, client=anonymous).status_code == 404


def trash_task(trash: str) -> TaskSpec:
    """A task of the client's: the trash-metal demonstration, scripted, in a world of two
    objects; the reward names `trash` as the trash."""
    objects = [
        ObjectSpec(name="Can", features=Features.from_dict({"color": "GREEN"}), mobility=Mobility.CARRIABLE),
        ObjectSpec(name="Bin", features=Features.from_dict({"color": "BLACK"}), mobility=Mobility.DISPOSAL),
    ]
    world = Environment(objects=objects)
    actions: list[MoveAction | GrabAction | DropAction | PushAction] = [
        MoveAction(move="Can"),
        GrabAction(grab="Can"),
        MoveAction(move="Bin"),
        DropAction.DROP,
    ]
    score = TrashCleaningRule(rule=TrashCleaningRuleKind.TRASH_CLEANING, trash=[trash], bin_="Bin", per_piece=80.0)
    return TaskSpec(
        id="cans",
        demonstration=ScriptedDemonstrationSpec(scripted=ScriptedDemonstration(environment=world, actions=actions)),
        environment=world,
        reward=RewardSpec(score=score),
    )


def test_a_bad_task_is_a_typed_422(client):
    response = create_task.sync_detailed(client=client, body=CreateTaskFromSpec(task=trash_task("Nothing")))
    assert response.status_code == 422
    assert isinstance(response.parsed, Error)
    assert response.parsed.error.code == "invalid"
    assert "Nothing" in response.parsed.error.message

    good = create_task.sync_detailed(client=client, body=CreateTaskFromSpec(task=trash_task("Can")))
    assert good.status_code == 201
    assert isinstance(good.parsed, TaskView)
    assert (good.parsed.name, good.parsed.n_objects, good.parsed.catalog_id) == ("cans", 2, None)


def test_an_episode_of_an_unknown_task_is_a_typed_422(client):
    learner = create_learner.sync(client=client, body=CreateLearner(name="no-task"))
    assert isinstance(learner, Learner)
    response = create_episode.sync_detailed(id=learner.id, client=client, body=CreateEpisode(task_id=987654))
    assert response.status_code == 422
    assert isinstance(response.parsed, Error)
    assert response.parsed.error.code == "invalid"


def test_progress_has_typed_fields(client):
    learner = create_learner.sync(client=client, body=CreateLearner(name="progress", seed=3))
    assert isinstance(learner, Learner)
    assert (learner.network_version, learner.agent.actions.move, learner.agent.actions.drop) == (0, 6.0, 5.0)
    assert isinstance(learner.counters, Counters)
    task = create_task.sync(client=client, body=CreateTaskFromCatalog(catalog_id="trash-metal"))
    assert isinstance(task, TaskView)
    assert (task.name, task.catalog_id, task.n_objects, task.demonstration_length) == (
        "trash-metal",
        "trash-metal",
        3,
        5,
    )

    episode = create_episode.sync(
        id=learner.id, client=client, body=CreateEpisode(task_id=task.id, mode=CreateEpisodeMode.EXPLOIT)
    )
    assert isinstance(episode, Episode)
    assert episode.mode is EpisodeMode.EXPLOIT
    assert isinstance(episode.policy, list)
    outcome = post_reward.sync(id=episode.id, client=client, body=PostReward(reward=0.0))
    assert isinstance(outcome, RewardOutcome)
    assert (outcome.duplicate, outcome.job, outcome.episode.reward) == (False, None, 0.0)
    again = post_reward.sync(id=episode.id, client=client, body=PostReward(reward=0.0))
    assert isinstance(again, RewardOutcome) and again.duplicate

    progress = get_progress.sync(id=learner.id, client=client)
    assert isinstance(progress, Progress)
    assert (progress.learner_id, progress.network_version, progress.practical_experiences) == (learner.id, 0, 1)
    assert isinstance(progress.sigma, float)
    assert isinstance(progress.counters, Counters) and progress.counters.practical_experiences == 1
    assert isinstance(progress.jobs, JobCounts) and progress.jobs.failed == 0
    [point] = progress.reward_history
    assert isinstance(point, RewardPoint)
    assert (point.episode_id, point.mode, point.reward) == (episode.id, EpisodeMode.EXPLOIT, 0.0)
    [t] = progress.tasks
    assert isinstance(t, TaskProgress)
    assert (t.task_id, t.name, t.episodes, t.expected_reward, t.best_possible) == (task.id, "trash-metal", 1, 0.0, 58.0)
    assert [v.version for v in progress.versions] == [0]
