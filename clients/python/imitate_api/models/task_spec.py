from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.task_kind import TaskKind
from ..models.task_set import TaskSet
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.environment import Environment
    from ..models.observed_demonstration_spec import ObservedDemonstrationSpec
    from ..models.reward_spec import RewardSpec
    from ..models.scripted_demonstration_spec import ScriptedDemonstrationSpec


T = TypeVar("T", bound="TaskSpec")


@_attrs_define
class TaskSpec:
    """A client's task, in the file form `imitate plan --task-file` reads. Beyond this shape the server checks that names
    refer to objects that exist and that the task is within its limits (64 observed states, 8 objects), and answers 422
    otherwise.

        Attributes:
            id (str): The task id: not blank, at most 200 bytes.
            demonstration (ObservedDemonstrationSpec | ScriptedDemonstrationSpec): A demonstration: the observed states
                themselves, or a scripted demonstrator run.
            environment (Environment): An environment: its objects and its start.
            reward (RewardSpec): A task's reward function.
            set_ (TaskSet | Unset): The catalog set of a task; `custom` for a client's own.
            kind (TaskKind | Unset): The kind of task; `custom` for a client's own.
            case (int | None | Unset): For evaluation instances: the case they test.
    """

    id: str
    demonstration: ObservedDemonstrationSpec | ScriptedDemonstrationSpec
    environment: Environment
    reward: RewardSpec
    set_: TaskSet | Unset = UNSET
    kind: TaskKind | Unset = UNSET
    case: int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.observed_demonstration_spec import ObservedDemonstrationSpec  # noqa: PLC0415

        id = self.id

        demonstration: dict[str, Any]
        if isinstance(self.demonstration, ObservedDemonstrationSpec):
            demonstration = self.demonstration.to_dict()
        else:
            demonstration = self.demonstration.to_dict()

        environment = self.environment.to_dict()

        reward = self.reward.to_dict()

        set_: str | Unset = UNSET
        if not isinstance(self.set_, Unset):
            set_ = self.set_.value

        kind: str | Unset = UNSET
        if not isinstance(self.kind, Unset):
            kind = self.kind.value

        case: int | None | Unset
        if isinstance(self.case, Unset):
            case = UNSET
        else:
            case = self.case

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "id": id,
                "demonstration": demonstration,
                "environment": environment,
                "reward": reward,
            }
        )
        if set_ is not UNSET:
            field_dict["set"] = set_
        if kind is not UNSET:
            field_dict["kind"] = kind
        if case is not UNSET:
            field_dict["case"] = case

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.environment import Environment  # noqa: PLC0415
        from ..models.observed_demonstration_spec import ObservedDemonstrationSpec  # noqa: PLC0415
        from ..models.reward_spec import RewardSpec  # noqa: PLC0415
        from ..models.scripted_demonstration_spec import ScriptedDemonstrationSpec  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        def _parse_demonstration(data: object) -> ObservedDemonstrationSpec | ScriptedDemonstrationSpec:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_demonstration_spec_type_0 = ObservedDemonstrationSpec.from_dict(data)

                return componentsschemas_demonstration_spec_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_demonstration_spec_type_1 = ScriptedDemonstrationSpec.from_dict(data)

            return componentsschemas_demonstration_spec_type_1

        demonstration = _parse_demonstration(d.pop("demonstration"))

        environment = Environment.from_dict(d.pop("environment"))

        reward = RewardSpec.from_dict(d.pop("reward"))

        _set_ = d.pop("set", UNSET)
        set_: TaskSet | Unset
        if isinstance(_set_, Unset):
            set_ = UNSET
        else:
            set_ = TaskSet(_set_)

        _kind = d.pop("kind", UNSET)
        kind: TaskKind | Unset
        if isinstance(_kind, Unset):
            kind = UNSET
        else:
            kind = TaskKind(_kind)

        def _parse_case(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        case = _parse_case(d.pop("case", UNSET))

        task_spec = cls(
            id=id,
            demonstration=demonstration,
            environment=environment,
            reward=reward,
            set_=set_,
            kind=kind,
            case=case,
        )

        return task_spec
