# openapi-python-client's configuration for imitate_api, the generated layer under the
# hand-written imitate_client (which the generator never writes). scripts/python-client passes it
# with `--meta pdm`; the generator's
# version (and ruff's, which formats the output) is pinned in generator-requirements.txt.
project_name_override: imitate-client
package_name_override: imitate_api
# The generator's default hooks for --meta pdm, spelled out: the output's formatting is part
# of what `scripts/python-client --check` compares.
post_hooks:
  - ruff check --fix-only .
  - ruff format .
# NamedAction is an anyOf of anonymous variants, which would be NamedActionType0..5 (the
# household's four, and another domain's action with objects, or without: a plain string).
class_overrides:
  NamedActionType0:
    class_name: MoveAction
    module_name: move_action
  NamedActionType1:
    class_name: GrabAction
    module_name: grab_action
  NamedActionType2:
    class_name: DropAction
    module_name: drop_action
  NamedActionType3:
    class_name: PushAction
    module_name: push_action
  NamedActionType4:
    class_name: DomainAction
    module_name: domain_action
# The other anonymous variants and inline objects would be named by position
# (ScoreRuleType1, ScoreRuleType1Rule, DemonstrationSpecType0, JobResultType0, ErrorError):
# names that say what they are, also in reprs and tracebacks.
  ScoreRuleType0:
    class_name: StateMatchRule
    module_name: state_match_rule
  ScoreRuleType1:
    class_name: TrashCleaningRule
    module_name: trash_cleaning_rule
  ScoreRuleType2:
    class_name: ToyCollectionRule
    module_name: toy_collection_rule
  DemonstrationSpecType0:
    class_name: ObservedDemonstrationSpec
    module_name: observed_demonstration_spec
  DemonstrationSpecType1:
    class_name: ScriptedDemonstrationSpec
    module_name: scripted_demonstration_spec
  JobResultType0:
    class_name: JobResult
    module_name: job_result
  JobProgressType0:
    class_name: JobProgress
    module_name: job_progress
  NetworkDocumentEncoderType0:
    class_name: NetworkEncoder
    module_name: network_encoder
  NetworkDocumentStatsType0:
    class_name: NetworkStats
    module_name: network_stats
  ErrorError:
    class_name: ErrorDetail
    module_name: error_detail
  AgentSpecActions:
    class_name: ActionCosts
    module_name: action_costs
  StateMatchRuleRule:
    class_name: StateMatchRuleKind
    module_name: state_match_rule_kind
  TrashCleaningRuleRule:
    class_name: TrashCleaningRuleKind
    module_name: trash_cleaning_rule_kind
  ToyCollectionRuleRule:
    class_name: ToyCollectionRuleKind
    module_name: toy_collection_rule_kind
  DashboardAssetAsset:
    class_name: DashboardAssetName
    module_name: dashboard_asset_name
