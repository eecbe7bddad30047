# openapi-python-client's configuration for imitate_client. scripts/python-client passes it
# with `--meta pdm`; the generator's
# version (and ruff's, which formats the output) is pinned in generator-requirements.txt.
project_name_override: imitate-client
package_name_override: imitate_client
# The generator's default hooks for --meta pdm, spelled out: the output's formatting is part
# of what `scripts/python-client --check` compares.
post_hooks:
  - ruff check --fix-only .
  - ruff format .
# NamedAction is a oneOf of four anonymous variants, which would be NamedActionType0..3.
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
