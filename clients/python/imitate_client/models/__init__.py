"""Contains all the data models used in inputs/outputs"""

from .agent_spec import AgentSpec
from .agent_spec_actions import AgentSpecActions
from .catalog_entry import CatalogEntry
from .counters import Counters
from .create_episode import CreateEpisode
from .create_episode_mode import CreateEpisodeMode
from .create_learner import CreateLearner
from .create_task_from_catalog import CreateTaskFromCatalog
from .create_task_from_spec import CreateTaskFromSpec
from .dashboard_asset_asset import DashboardAssetAsset
from .demonstrated_object import DemonstratedObject
from .demonstration_spec_type_0 import DemonstrationSpecType0
from .demonstration_spec_type_1 import DemonstrationSpecType1
from .drop_action import DropAction
from .environment import Environment
from .episode import Episode
from .episode_mode import EpisodeMode
from .episode_status import EpisodeStatus
from .error import Error
from .error_error import ErrorError
from .feature_attribute import FeatureAttribute
from .features import Features
from .grab_action import GrabAction
from .health import Health
from .health_status import HealthStatus
from .job import Job
from .job_counts import JobCounts
from .job_kind import JobKind
from .job_payload import JobPayload
from .job_progress_type_0 import JobProgressType0
from .job_result_type_0 import JobResultType0
from .job_status import JobStatus
from .learner import Learner
from .learning_config import LearningConfig
from .learning_config_encoding import LearningConfigEncoding
from .learning_config_encoding_kind import LearningConfigEncodingKind
from .learning_config_input import LearningConfigInput
from .learning_config_input_encoding import LearningConfigInputEncoding
from .learning_config_input_encoding_kind import LearningConfigInputEncodingKind
from .mobility import Mobility
from .move_action import MoveAction
from .network_document import NetworkDocument
from .network_document_encoder_type_0 import NetworkDocumentEncoderType0
from .network_document_model import NetworkDocumentModel
from .network_document_model_kind import NetworkDocumentModelKind
from .network_document_stats_type_0 import NetworkDocumentStatsType0
from .network_version import NetworkVersion
from .network_version_stats import NetworkVersionStats
from .object_spec import ObjectSpec
from .observed_demonstration import ObservedDemonstration
from .observed_demonstration_states_item import ObservedDemonstrationStatesItem
from .observed_object import ObservedObject
from .openapi_document_response_200 import OpenapiDocumentResponse200
from .post_reward import PostReward
from .progress import Progress
from .progress_event import ProgressEvent
from .progress_event_data import ProgressEventData
from .push_action import PushAction
from .relation import Relation
from .reward_outcome import RewardOutcome
from .reward_point import RewardPoint
from .reward_spec import RewardSpec
from .reward_spec_correspondence import RewardSpecCorrespondence
from .score_rule_type_0 import ScoreRuleType0
from .score_rule_type_0_rule import ScoreRuleType0Rule
from .score_rule_type_1 import ScoreRuleType1
from .score_rule_type_1_rule import ScoreRuleType1Rule
from .score_rule_type_2 import ScoreRuleType2
from .score_rule_type_2_rule import ScoreRuleType2Rule
from .scripted_demonstration import ScriptedDemonstration
from .start_practice import StartPractice
from .start_spec import StartSpec
from .start_spec_beside import StartSpecBeside
from .task import Task
from .task_kind import TaskKind
from .task_progress import TaskProgress
from .task_set import TaskSet
from .task_spec import TaskSpec
from .task_view import TaskView

__all__ = (
    "AgentSpec",
    "AgentSpecActions",
    "CatalogEntry",
    "Counters",
    "CreateEpisode",
    "CreateEpisodeMode",
    "CreateLearner",
    "CreateTaskFromCatalog",
    "CreateTaskFromSpec",
    "DashboardAssetAsset",
    "DemonstratedObject",
    "DemonstrationSpecType0",
    "DemonstrationSpecType1",
    "DropAction",
    "Environment",
    "Episode",
    "EpisodeMode",
    "EpisodeStatus",
    "Error",
    "ErrorError",
    "FeatureAttribute",
    "Features",
    "GrabAction",
    "Health",
    "HealthStatus",
    "Job",
    "JobCounts",
    "JobKind",
    "JobPayload",
    "JobProgressType0",
    "JobResultType0",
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
    "NetworkDocumentEncoderType0",
    "NetworkDocumentModel",
    "NetworkDocumentModelKind",
    "NetworkDocumentStatsType0",
    "NetworkVersion",
    "NetworkVersionStats",
    "ObjectSpec",
    "ObservedDemonstration",
    "ObservedDemonstrationStatesItem",
    "ObservedObject",
    "OpenapiDocumentResponse200",
    "PostReward",
    "Progress",
    "ProgressEvent",
    "ProgressEventData",
    "PushAction",
    "Relation",
    "RewardOutcome",
    "RewardPoint",
    "RewardSpec",
    "RewardSpecCorrespondence",
    "ScoreRuleType0",
    "ScoreRuleType0Rule",
    "ScoreRuleType1",
    "ScoreRuleType1Rule",
    "ScoreRuleType2",
    "ScoreRuleType2Rule",
    "ScriptedDemonstration",
    "StartPractice",
    "StartSpec",
    "StartSpecBeside",
    "Task",
    "TaskKind",
    "TaskProgress",
    "TaskSet",
    "TaskSpec",
    "TaskView",
)
