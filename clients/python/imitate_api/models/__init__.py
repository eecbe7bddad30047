"""Contains all the data models used in inputs/outputs"""

from .action_costs import ActionCosts
from .agent_spec import AgentSpec
from .catalog_entry import CatalogEntry
from .counters import Counters
from .create_episode import CreateEpisode
from .create_episode_mode import CreateEpisodeMode
from .create_learner import CreateLearner
from .create_task_from_catalog import CreateTaskFromCatalog
from .create_task_from_spec import CreateTaskFromSpec
from .dashboard_asset_name import DashboardAssetName
from .demonstrated_object import DemonstratedObject
from .domain import Domain
from .domain_action import DomainAction
from .domain_file import DomainFile
from .domain_file_actions_item import DomainFileActionsItem
from .domain_file_actions_item_parameters_item import DomainFileActionsItemParametersItem
from .domain_file_agent_relation import DomainFileAgentRelation
from .domain_file_agent_relation_rules_item import DomainFileAgentRelationRulesItem
from .domain_file_condition import DomainFileCondition
from .domain_file_constants_item import DomainFileConstantsItem
from .domain_file_effect import DomainFileEffect
from .domain_file_features import DomainFileFeatures
from .domain_file_hand_coded import DomainFileHandCoded
from .domain_file_hand_coded_carry_item import DomainFileHandCodedCarryItem
from .domain_file_hand_coded_wildcards_item import DomainFileHandCodedWildcardsItem
from .domain_file_kinds_item import DomainFileKindsItem
from .domain_file_predicates_item import DomainFilePredicatesItem
from .drop_action import DropAction
from .environment import Environment
from .episode import Episode
from .episode_mode import EpisodeMode
from .episode_status import EpisodeStatus
from .error import Error
from .error_detail import ErrorDetail
from .feature_attribute import FeatureAttribute
from .features import Features
from .grab_action import GrabAction
from .health import Health
from .health_status import HealthStatus
from .job import Job
from .job_counts import JobCounts
from .job_kind import JobKind
from .job_payload import JobPayload
from .job_progress import JobProgress
from .job_result import JobResult
from .job_status import JobStatus
from .learner import Learner
from .learning_config import LearningConfig
from .learning_config_encoding import LearningConfigEncoding
from .learning_config_encoding_kind import LearningConfigEncodingKind
from .learning_config_input import LearningConfigInput
from .learning_config_input_encoding import LearningConfigInputEncoding
from .learning_config_input_encoding_kind import LearningConfigInputEncodingKind
from .move_action import MoveAction
from .network_document import NetworkDocument
from .network_document_model import NetworkDocumentModel
from .network_document_model_kind import NetworkDocumentModelKind
from .network_encoder import NetworkEncoder
from .network_stats import NetworkStats
from .network_version import NetworkVersion
from .network_version_stats import NetworkVersionStats
from .object_spec import ObjectSpec
from .observation_with_links import ObservationWithLinks
from .observed_demonstration import ObservedDemonstration
from .observed_demonstration_spec import ObservedDemonstrationSpec
from .observed_object import ObservedObject
from .observed_state import ObservedState
from .observed_state_with_links import ObservedStateWithLinks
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
from .scripted_demonstration import ScriptedDemonstration
from .scripted_demonstration_spec import ScriptedDemonstrationSpec
from .start_practice import StartPractice
from .start_spec import StartSpec
from .start_spec_beside import StartSpecBeside
from .state_match_rule import StateMatchRule
from .state_match_rule_kind import StateMatchRuleKind
from .task import Task
from .task_kind import TaskKind
from .task_progress import TaskProgress
from .task_set import TaskSet
from .task_spec import TaskSpec
from .task_view import TaskView
from .toy_collection_rule import ToyCollectionRule
from .toy_collection_rule_kind import ToyCollectionRuleKind
from .trash_cleaning_rule import TrashCleaningRule
from .trash_cleaning_rule_kind import TrashCleaningRuleKind

__all__ = (
    "ActionCosts",
    "AgentSpec",
    "CatalogEntry",
    "Counters",
    "CreateEpisode",
    "CreateEpisodeMode",
    "CreateLearner",
    "CreateTaskFromCatalog",
    "CreateTaskFromSpec",
    "DashboardAssetName",
    "DemonstratedObject",
    "Domain",
    "DomainAction",
    "DomainFile",
    "DomainFileActionsItem",
    "DomainFileActionsItemParametersItem",
    "DomainFileAgentRelation",
    "DomainFileAgentRelationRulesItem",
    "DomainFileCondition",
    "DomainFileConstantsItem",
    "DomainFileEffect",
    "DomainFileFeatures",
    "DomainFileHandCoded",
    "DomainFileHandCodedCarryItem",
    "DomainFileHandCodedWildcardsItem",
    "DomainFileKindsItem",
    "DomainFilePredicatesItem",
    "DropAction",
    "Environment",
    "Episode",
    "EpisodeMode",
    "EpisodeStatus",
    "Error",
    "ErrorDetail",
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
    "MoveAction",
    "NetworkDocument",
    "NetworkDocumentModel",
    "NetworkDocumentModelKind",
    "NetworkEncoder",
    "NetworkStats",
    "NetworkVersion",
    "NetworkVersionStats",
    "ObjectSpec",
    "ObservationWithLinks",
    "ObservedDemonstration",
    "ObservedDemonstrationSpec",
    "ObservedObject",
    "ObservedState",
    "ObservedStateWithLinks",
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
    "ScriptedDemonstration",
    "ScriptedDemonstrationSpec",
    "StartPractice",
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
)
