#!/usr/bin/env python3
"""Trains a learner of an imitate server on the catalog task trash-metal, as a trainer does.

    python examples/train.py [--url URL] [--token TOKEN] [--episodes N] [--seed S]

The server plans each episode's policy; this script is the trainer: it executes the policy
in its own environment (a small simulator of trash-metal, below), posts the reward it got,
and reads the learner's progress. A reward better than the learner's expected one queues a
derivation job on the server and, after it, a retraining job that writes a new network
version. The script runs episodes until the learner's greedy policy earns the task's best
reward (or the learner reaches `--until-version`, or `--episodes` exploratory episodes are
spent), waiting for those jobs after each improvement, then plans one greedy episode.

Exit status 0 if the learner improved (a network version >= 1 whose greedy policy earns more
than the first one did), 1 if not within `--episodes`, 2 on a usage or server error.

Only the client `imitate_client.Imitate` talks to the server. The URL and the write token
also come from IMITATE_URL (default http://127.0.0.1:8080) and IMITATE_TOKEN (none, or empty:
no token is sent, as a server started without --token-file expects).
"""

from __future__ import annotations

import argparse
import sys
import time

from imitate_client import (
    Action,
    DropAction,
    Episode,
    EpisodeMode,
    GrabAction,
    Imitate,
    ImitateError,
    MoveAction,
    Progress,
    PushAction,
    RewardOutcome,
)

TASK = "trash-metal"

# ---------------------------------------------------------------------------------------------
# The trainer's environment: trash-metal, and its reward.
#
# The server never scores a policy: the trainer executes it and says what it earned. This is
# the catalog's trash-metal world (what `imitate tasks --json` lists; the household simulator
# of src/world/simulator.rs) and its trash-cleaning rule (src/task/reward.rs):
#
#   reward = task score - harm - action costs
#   task score: 80 for each piece of trash in the bin; for a piece left, 75 % of 80 when
#               holding it next to the bin, 50 % when holding it (or standing next to the bin
#               and the piece), 25 % when next to it, else 0
#   harm:       40 for each protected object destroyed (here Obstacle and Trashcan, which
#               cannot be carried, so never)
#   costs:      move 6, grab 5, drop 5
#
# The best policy, move(ObjA) grab(ObjA) move(Trashcan) drop, earns 80 - 22 = 58, as
# `imitate plan --task trash-metal --distance hand-coded` reports. (The rule scores the last
# state that matches the demonstration's goal, else the final one; in this world they score
# alike, since trash never leaves the bin.)
# ---------------------------------------------------------------------------------------------
OBJECTS = {"ObjA": "carriable", "Obstacle": "fixed", "Trashcan": "disposal"}
TRASH, BIN, PER_PIECE = ["ObjA"], "Trashcan", 80.0
PROTECTED, HARM_PENALTY = ["Obstacle", "Trashcan"], 40.0
COSTS = {"move": 6.0, "grab": 5.0, "drop": 5.0}
BEST = 58.0


def execute_trash_metal(policy: list[Action]) -> float:
    """Executes a policy in the trash-metal world and returns the environment's reward."""
    place: dict[str, int | str] = {name: i for i, name in enumerate(OBJECTS)}  # a place, "held" or "gone"
    agent = len(OBJECTS)  # the agent starts apart from every object: all of them AWAY
    cost = 0.0
    for action in policy:
        target = place.get(action.move) if isinstance(action, MoveAction) else None
        if isinstance(target, int) and target != agent:  # present, not held, and AWAY
            agent = target
            cost += COSTS["move"]
        elif (
            isinstance(action, GrabAction)
            and "held" not in place.values()
            and OBJECTS.get(action.grab) == "carriable"
            and place.get(action.grab) == agent
        ):
            place[action.grab] = "held"
            cost += COSTS["grab"]
        elif action == DropAction.DROP and "held" in place.values():
            held = next(name for name, p in place.items() if p == "held")
            bin_here = any(OBJECTS[name] == "disposal" and p == agent for name, p in place.items())
            place[held] = "gone" if bin_here else agent
            cost += COSTS["drop"]
        else:
            raise ValueError(f"{format_action(action)} cannot be taken here (policy: {format_policy(policy)})")

    def relation(name: str) -> str | None:
        p = place[name]
        return None if p == "gone" else "HELD" if p == "held" else "NEXT" if p == agent else "AWAY"

    left = [t for t in TRASH if relation(t) is not None]
    next_bin = relation(BIN) == "NEXT"
    holding = any(relation(t) == "HELD" for t in left)
    next_piece = any(relation(t) == "NEXT" for t in left)
    if not left:
        partial = 0.0
    elif next_bin and holding:
        partial = 0.75
    elif holding or (next_bin and next_piece):
        partial = 0.5
    elif next_piece:
        partial = 0.25
    else:
        partial = 0.0
    task_score = PER_PIECE * (len(TRASH) - len(left) + partial)
    harm = HARM_PENALTY * sum(relation(name) is None for name in PROTECTED)
    return task_score - harm - cost


# ---------------------------------------------------------------------------------------------


def format_action(action: Action) -> str:
    if isinstance(action, MoveAction):
        return f"move({action.move})"
    if isinstance(action, GrabAction):
        return f"grab({action.grab})"
    if isinstance(action, PushAction):
        return f"push({', '.join(action.push)})"
    return "drop"


def format_policy(policy) -> str:
    return " ".join(format_action(a) for a in policy) or "(nothing)"


def run_episode(imitate: Imitate, learner: int, task: int, mode: str) -> tuple[Episode, float, RewardOutcome]:
    """Plans an episode, executes its policy and posts the reward; prints one line."""
    episode = imitate.plan_episode(learner, task, mode)
    reward = execute_trash_metal(episode.policy)
    outcome = imitate.post_reward(episode, reward)
    expected = "unknown" if outcome.expected_reward is None else f"{outcome.expected_reward:g}"
    job = f", queued {outcome.job.kind.value} job {outcome.job.id}" if outcome.job is not None else ""
    sigma = f" sigma {episode.sigma:.2f}" if episode.mode == EpisodeMode.EXPLORE else ""
    print(
        f"episode {episode.id:4d}  {episode.mode.value:7s} v{episode.network_version}{sigma}  "
        f"{format_policy(episode.policy)}  reward {reward:g} (expected {expected}){job}"
    )
    return episode, reward, outcome


def print_progress(p: Progress) -> None:
    c = p.counters
    print(
        f"progress: network version {p.network_version}, {p.practical_experiences} rewarded episodes "
        f"({p.explorations} exploratory), sigma {p.sigma:.2f}, improvements {c.improvements}, "
        f"verified {c.verified}, failed {c.failed}; jobs succeeded {p.jobs.succeeded}, failed {p.jobs.failed}"
    )
    for t in p.tasks:
        print(
            f"  task {t.name}: expected reward {t.expected_reward} (at version {t.expected_reward_version}), "
            f"best {t.best_reward}, best possible {t.best_possible}"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", help="the server (default: IMITATE_URL, then http://127.0.0.1:8080)")
    parser.add_argument("--token", help="the write token (default: IMITATE_TOKEN; none for a server without one)")
    parser.add_argument("--episodes", type=int, default=200, help="at most this many exploratory episodes")
    parser.add_argument(
        "--until-version", type=int, help="stop exploring at this network version (default: at the best reward)"
    )
    parser.add_argument("--seed", type=int, default=1, help="the learner's seed")
    parser.add_argument("--name", default="trash-metal-trainer", help="the learner's name")
    parser.add_argument("--job-timeout", type=float, default=180.0, help="seconds to wait for a derivation's jobs")
    args = parser.parse_args()

    try:
        with Imitate(args.url, args.token) as imitate:
            return train(imitate, args)
    except (ImitateError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


def train(imitate: Imitate, args: argparse.Namespace) -> int:
    learner = imitate.create_learner(args.name, seed=args.seed)
    costs = learner.agent.actions
    print(
        f"learner {learner.id} ({learner.name}): network version {learner.network_version}, "
        f"action costs move {costs.move:g} grab {costs.grab:g} drop {costs.drop:g}"
    )
    task = imitate.create_task(TASK)
    print(
        f"task {task.id} ({task.name}): {task.n_objects} objects, demonstration of {task.demonstration_length} states"
    )

    # The greedy policy of the untrained network, for comparison.
    _, first_reward, _ = run_episode(imitate, learner.id, task.id, "exploit")

    # `auto` explores, except right after a new network version, whose greedy reward is
    # not known yet: then it exploits once.
    explored = 0
    p = imitate.progress(learner)
    while explored < args.episodes and (args.until_version is None or p.network_version < args.until_version):
        episode, _, outcome = run_episode(imitate, learner.id, task.id, "auto")
        explored += episode.mode == EpisodeMode.EXPLORE
        if outcome.job is not None:
            start = time.monotonic()
            # The derivation's job, then the retraining it queues: everything of the learner.
            p = imitate.wait_idle(learner, timeout=args.job_timeout)
            print(f"  jobs done in {time.monotonic() - start:.1f} s: network version {p.network_version}")
        else:
            p = imitate.progress(learner)
        if p.tasks and all(
            t.best_possible is not None and (t.expected_reward or 0) >= t.best_possible for t in p.tasks
        ):
            break  # the greedy policy earns the best there is: nothing left to learn
    p = imitate.wait_idle(learner, timeout=args.job_timeout)
    print(f"explored {explored} episodes")
    print_progress(p)

    greedy, greedy_reward, _ = run_episode(imitate, learner.id, task.id, "exploit")
    print(
        f"greedy policy at version {greedy.network_version}: {format_policy(greedy.policy)}, "
        f"reward {greedy_reward:g} (first greedy reward {first_reward:g}, best {BEST:g})"
    )
    if p.network_version >= 1 and greedy_reward > first_reward:
        print(
            f"the learner improved: network version {p.network_version}, reward {first_reward:g} -> {greedy_reward:g}"
        )
        return 0
    print(
        f"the learner did not improve in {explored} exploratory episodes "
        f"(network version {p.network_version}, greedy reward {greedy_reward:g})",
        file=sys.stderr,
    )
    return 1


if __name__ == "__main__":
    sys.exit(main())
