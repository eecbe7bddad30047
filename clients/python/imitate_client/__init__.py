"""imitate_client: the Python client of `imitate serve`, as a researcher uses it.

    from imitate_client import Imitate, ImitateError

    with Imitate() as imitate:                      # $IMITATE_URL, $IMITATE_TOKEN
        learner = imitate.create_learner("robot-1", seed=5)
        task = imitate.create_task("trash-metal")
        episode = imitate.plan_episode(learner, task)
        outcome = imitate.post_reward(episode, reward=14.0)
        if outcome.job:
            imitate.wait(outcome.job)

This package is written by hand over `imitate_api`, which openapi-python-client generates
from openapi/openapi.json (one module per operation, the `Response` with status and headers,
asyncio functions); the models below are that layer's, re-exported here so that one import
gives everything. Names that the generator would have made up from positions
(`ScoreRuleType1`) are set in clients/python/generator-config.yaml.
"""

from enum import StrEnum

from imitate_api.models import (
    ActionCosts,
    AgentSpec,
    CatalogEntry,
    Counters,
    CreateEpisodeMode,
    DemonstratedObject,
    Domain,
    DomainAction,
    DomainFile,
    DropAction,
    Environment,
    Episode,
    EpisodeMode,
    EpisodeStatus,
    FeatureAttribute,
    Features,
    GrabAction,
    Health,
    HealthStatus,
    Job,
    JobCounts,
    JobKind,
    JobPayload,
    JobProgress,
    JobResult,
    JobStatus,
    Learner,
    LearningConfig,
    LearningConfigEncoding,
    LearningConfigEncodingKind,
    LearningConfigInput,
    LearningConfigInputEncoding,
    LearningConfigInputEncodingKind,
    MoveAction,
    NetworkDocument,
    NetworkDocumentModel,
    NetworkDocumentModelKind,
    NetworkEncoder,
    NetworkStats,
    NetworkVersion,
    NetworkVersionStats,
    ObjectSpec,
    ObservedDemonstration,
    ObservedDemonstrationSpec,
    ObservedObject,
    ObservedState,
    ObservedStateWithLinks,
    Progress,
    ProgressEvent,
    ProgressEventData,
    PushAction,
    Relation,
    RewardOutcome,
    RewardPoint,
    RewardSpec,
    RewardSpecCorrespondence,
    ScriptedDemonstration,
    ScriptedDemonstrationSpec,
    StartSpec,
    StartSpecBeside,
    StateMatchRule,
    StateMatchRuleKind,
    Task,
    TaskKind,
    TaskProgress,
    TaskSet,
    TaskSpec,
    TaskView,
    ToyCollectionRule,
    ToyCollectionRuleKind,
    TrashCleaningRule,
    TrashCleaningRuleKind,
)

from ._client import Imitate
from ._errors import ImitateError


class Mobility(StrEnum):
    """The household's object kinds. An object's kind is a string of its domain (the
    kitchen's `item`, `container`, `surface`); these are the household's, kept under the
    name the client always gave them."""

    FIXED = "fixed"
    CARRIABLE = "carriable"
    DISPOSAL = "disposal"


# A policy's actions, as `Episode.policy` holds them.
Action = MoveAction | GrabAction | DropAction | PushAction | DomainAction | str
# A task's reward rule, as `RewardSpec.score` holds it.
ScoreRule = StateMatchRule | TrashCleaningRule | ToyCollectionRule

__all__ = [
    "Imitate",
    "ImitateError",
    "Action",
    "ScoreRule",
    "ActionCosts",
    "AgentSpec",
    "CatalogEntry",
    "Counters",
    "CreateEpisodeMode",
    "DemonstratedObject",
    "Domain",
    "DomainAction",
    "DomainFile",
    "DropAction",
    "Environment",
    "Episode",
    "EpisodeMode",
    "EpisodeStatus",
    "FeatureAttribute",
    "Features",
    "GrabAction",
    "Health",
    "HealthStatus",
    "Job",
    "JobCounts",
    "JobKind",
    "JobPayload",
    "JobProgress",
    "JobResult",
    "JobStatus",
    "Learner",
    "LearningConfig",
    "LearningConfigEncoding",
    "LearningConfigEncodingKind",
    "LearningConfigInput",
    "LearningConfigInputEncoding",
    "LearningConfigInputEncodingKind",
    "Mobility",
    "MoveAction",
    "NetworkDocument",
    "NetworkDocumentModel",
    "NetworkDocumentModelKind",
    "NetworkEncoder",
    "NetworkStats",
    "NetworkVersion",
    "NetworkVersionStats",
    "ObjectSpec",
    "ObservedDemonstration",
    "ObservedDemonstrationSpec",
    "ObservedObject",
    "ObservedState",
    "ObservedStateWithLinks",
    "Progress",
    "ProgressEvent",
    "ProgressEventData",
    "PushAction",
    "Relation",
    "RewardOutcome",
    "RewardPoint",
    "RewardSpec",
    "RewardSpecCorrespondence",
    "ScriptedDemonstration",
    "ScriptedDemonstrationSpec",
    "StartSpec",
    "StartSpecBeside",
    "StateMatchRule",
    "StateMatchRuleKind",
    "Task",
    "TaskKind",
    "TaskProgress",
    "TaskSet",
    "TaskSpec",
    "TaskView",
    "ToyCollectionRule",
    "ToyCollectionRuleKind",
    "TrashCleaningRule",
    "TrashCleaningRuleKind",
]
